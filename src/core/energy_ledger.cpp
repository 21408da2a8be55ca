// The soil's energy budget (energy_ledger.h): the same contact law as the
// force kernels (force_kernels.cpp), read at the end of a step, without
// touching any state.
#include "rhizodem/core/energy_ledger.h"

#include <algorithm>
#include <cmath>

namespace rhizodem {
namespace {

struct ContactPart {
  double kn_overlap2 = 0, kt_h2 = 0, cohesive = 0, damping_power = 0, tangential_power = 0;
};

// One contact seen from its relative motion: the law of contact_force.h
// (contactLaw) read at the end of a step, the spring not advanced.
void addContact(double gap, double nx, double ny, double dvx, double dvy, double spin_vt,
                double sqrt_meff, double h, double mu, bool damp, bool fric, bool coh,
                const ContactCoefficients& c, EnergySnapshot& s) {
  const double overlap = std::max(-gap, 0.0);
  const double vn = dvx * nx + dvy * ny;
  double fn = c.kn * overlap;
  s.normal_spring += 0.5 * c.kn * overlap * overlap;
  if (damp && overlap > 0.0 && vn < 0.0) {
    fn -= c.damp_n * sqrt_meff * vn;
    s.damping_power += c.damp_n * sqrt_meff * vn * vn;
  }
  if (fric) {
    const double vt = -dvx * ny + dvy * nx - spin_vt;
    double trial = -c.kt * h;
    if (damp) trial -= c.damp_t * sqrt_meff * vt;
    const double lim = mu * fn;
    const double ft = std::clamp(trial, -lim, lim);
    s.tangential_spring += 0.5 * c.kt * h * h;
    s.tangential_power += ft * vt;
  }
  if (coh) s.cohesive += c.fc * (gap - c.debond);
}

}  // namespace

EnergySnapshot energySnapshot(const Particles& p, const NeighborList& nl,
                              const ContactCoefficients& c, EffectSet e,
                              const Eigen::Vector2d& gravity, const RootLoad& root) {
  const bool damp = e.has(Effect::Damping), fric = e.has(Effect::Friction),
             coh = e.has(Effect::Cohesion);
  EnergySnapshot s;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    s.kinetic += 0.5 * p.mass[i] * p.v.col(i).squaredNorm() +
                 0.25 * p.mass[i] * p.radius[i] * p.radius[i] * p.omega[i] * p.omega[i];
    s.gravity -= p.mass[i] * gravity.dot(p.x.col(i));
  }
  const double extra = coh ? c.debond : 0.0;
  for (std::size_t k = 0; k < nl.nb.size(); ++k) {
    const int i = nl.pair_i[k], j = nl.nb[k];
    const Eigen::Vector2d d = p.x.col(i) - p.x.col(j);
    const double sum_r = p.radius[i] + p.radius[j];
    const double dist = d.norm();
    if (!(dist < sum_r + extra)) continue;
    const Eigen::Vector2d dv = p.v.col(i) - p.v.col(j);
    addContact(dist - sum_r, d.x() / dist, d.y() / dist, dv.x(), dv.y(),
               p.radius[i] * p.omega[i] + p.radius[j] * p.omega[j], nl.sqrt_meff[k],
               fric ? nl.hist[k] : 0.0, c.mu, damp, fric, coh, c, s);
  }
  for (const WallCandidate& w : nl.walls) {
    const int i = w.i;
    double nx = 0, ny = 0, gap = 0;
    switch (w.wall) {
      case kFloor: ny = 1; gap = p.x(1, i) - p.radius[i]; break;
      case kLeftWall: nx = 1; gap = p.x(0, i) - p.radius[i]; break;
      default: nx = -1; gap = c.box_width - p.x(0, i) - p.radius[i]; break;
    }
    if (gap >= 0.0) continue;
    const double sm = p.inv_mass[i] > 0.0 ? 1.0 / std::sqrt(p.inv_mass[i]) : 0.0;
    addContact(gap, nx, ny, p.v(0, i), p.v(1, i), p.radius[i] * p.omega[i], sm,
               fric ? nl.wall_hist[3 * i + w.wall] : 0.0, c.mu_wall, damp, fric, false, c, s);
  }
  if (root.force) {
    const auto power = [&](int i) {
      s.root_power += root.force->col(i).dot(p.v.col(i)) + (*root.torque)[i] * p.omega[i];
    };
    if (root.ids)
      for (int i : *root.ids) power(i);
    else
      for (std::size_t i = 0; i < n; ++i) power(static_cast<int>(i));
  }
  return s;
}

void EnergyLedger::start(const EnergySnapshot& s) {
  last_ = s;
  initial_ = s.stored();
  damping_ = tangential_ = root_work_ = 0.0;
  steps_ = 0;
}

void EnergyLedger::add(const EnergySnapshot& s, double dt) {
  damping_ += 0.5 * dt * (last_.damping_power + s.damping_power);
  tangential_ += -0.5 * dt * (last_.tangential_power + s.tangential_power) -
                 (s.tangential_spring - last_.tangential_spring);
  root_work_ += 0.5 * dt * (last_.root_power + s.root_power);
  last_ = s;
  ++steps_;
}

double EnergyLedger::residual() const {
  return last_.stored() - initial_ + damping_ + tangential_ - root_work_;
}

}  // namespace rhizodem

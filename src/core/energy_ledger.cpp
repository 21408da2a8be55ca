// The soil's energy budget (energy_ledger.h): the contact law of the force
// passes (contact_force.h: contactLaw) read at the end of a step, without
// touching any state.
#include "rhizodem/core/energy_ledger.h"

#include <algorithm>
#include <cmath>

#include "contact_force.h"

namespace rhizodem {
namespace {

// One contact at the end of a step: the law with its spring not advanced
// (`at_rest` has δt = 0), and what it stores and dissipates. The cohesive
// energy is the caller's (the law's f_c does not enter its other parts).
template <bool Damp, bool Fric>
void addContact(const detail::ContactInput& in, const ContactCoefficients& at_rest,
                EnergySnapshot& s) {
  const detail::ContactForce f =
      detail::contactLaw<Damp, Fric, false, detail::BodyArithmetic>(in, at_rest);
  s.normal_spring += 0.5 * f.elastic * in.overlap;
  // The dashpot's part is nonzero only while approaching (n·Δv < 0).
  if constexpr (Damp) s.damping_power -= f.damping * f.vn;
  if constexpr (Fric) {
    s.tangential_spring += 0.5 * at_rest.kt * in.hist * in.hist;
    s.tangential_power += f.ft * f.vt;
  }
}

template <bool Damp, bool Fric>
void addContacts(const Particles& p, const NeighborList& nl, const ContactCoefficients& c,
                 bool coh, EnergySnapshot& s) {
  ContactCoefficients at_rest = c;
  at_rest.dt = 0.0;
  const double extra = coh ? c.debond : 0.0;
  for (std::size_t k = 0; k < nl.nb.size(); ++k) {
    const int i = nl.pair_i[k], j = nl.nb[k];
    const Eigen::Vector2d d = p.x.col(i) - p.x.col(j);
    const double sum_r = p.radius[i] + p.radius[j];
    const double dist = d.norm();
    if (!(dist < sum_r + extra)) continue;
    const Eigen::Vector2d dv = p.v.col(i) - p.v.col(j);
    detail::ContactInput in;
    in.overlap = std::max(sum_r - dist, 0.0);
    in.nx = d.x() / dist;
    in.ny = d.y() / dist;
    in.dvx = dv.x();
    in.dvy = dv.y();
    in.ri = p.radius[i];
    in.rj = p.radius[j];
    in.wi = p.omega[i];
    in.wj = p.omega[j];
    in.sqrt_meff = nl.sqrt_meff[k];
    in.mu = c.mu;
    in.hist = Fric ? nl.hist[k] : 0.0;
    addContact<Damp, Fric>(in, at_rest, s);
    if (coh) s.cohesive += c.fc * (dist - sum_r - c.debond);
  }
  for (const WallCandidate& w : nl.walls) {
    const int i = w.i;
    detail::ContactInput in;
    double gap = 0;
    switch (w.wall) {
      case kFloor: in.ny = 1; gap = p.x(1, i) - p.radius[i]; break;
      case kLeftWall: in.nx = 1; gap = p.x(0, i) - p.radius[i]; break;
      default: in.nx = -1; gap = c.box_width - p.x(0, i) - p.radius[i]; break;
    }
    if (gap >= 0.0) continue;
    in.overlap = -gap;
    in.dvx = p.v(0, i);
    in.dvy = p.v(1, i);
    in.ri = p.radius[i];
    in.wi = p.omega[i];
    in.sqrt_meff = detail::sqrtEffectiveMass(p.inv_mass[i]);
    in.mu = c.mu_wall;
    in.hist = Fric ? nl.wall_hist[3 * i + w.wall] : 0.0;
    addContact<Damp, Fric>(in, at_rest, s);
  }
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
  if (damp)
    fric ? addContacts<true, true>(p, nl, c, coh, s) : addContacts<true, false>(p, nl, c, coh, s);
  else
    fric ? addContacts<false, true>(p, nl, c, coh, s) : addContacts<false, false>(p, nl, c, coh, s);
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

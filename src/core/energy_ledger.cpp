// The soil's energy budget (energy_ledger.h): the contact law of the force
// passes (contact_force.h: contactLaw) read at the end of a step, without
// touching any state. Built with the force kernels' flags (CMakeLists.txt) so
// that its pair loop vectorizes like theirs.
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

// The pairs in blocks, as the force pass takes them (force_kernels.cpp): a
// first loop evaluates every entry, touching or not, without branches (so that
// it vectorizes), and writes what the touching ones store and dissipate; a
// second adds them up in entry order (an entry that does not touch adds 0).
constexpr std::size_t kBlock = 256;

struct PairEnergies {
  double normal[kBlock], tangential[kBlock], cohesive[kBlock], damping[kBlock], sliding[kBlock];
};

template <bool Damp, bool Fric, bool Coh>
void pairBlock(const Particles& p, const NeighborList& nl, const ContactCoefficients& at_rest,
               std::size_t k0, std::size_t len, PairEnergies& out) {
  const double* __restrict x = p.x.data();
  const double* __restrict v = p.v.data();
  const double* __restrict w = p.omega.data();
  const double* __restrict r = p.radius.data();
  const int* __restrict pi = nl.pair_i.data() + k0;
  const int* __restrict pj = nl.nb.data() + k0;
  const double* __restrict sm = nl.sqrt_meff.data() + k0;
  const double* __restrict hist = nl.hist.data() + k0;
  double* __restrict normal = out.normal;
  double* __restrict tangential = out.tangential;
  double* __restrict cohesive = out.cohesive;
  double* __restrict damping = out.damping;
  double* __restrict sliding = out.sliding;
  const double extra = Coh ? at_rest.debond : 0.0;
#pragma GCC ivdep
  for (std::size_t k = 0; k < len; ++k) {
    const int i = pi[k], j = pj[k];
    const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
    const double sum_r = r[i] + r[j];
    // The distance and normal as the force pass computes them.
    const double dist = std::sqrt(std::fma(dx, dx, dy * dy));
    const double inv_dist = 1.0 / dist;
    const bool touch = dist < sum_r + extra;
    detail::ContactInput in;
    in.overlap = std::max(sum_r - dist, 0.0);
    in.nx = dx * inv_dist;
    in.ny = dy * inv_dist;
    if constexpr (Damp || Fric) {
      in.dvx = v[2 * i] - v[2 * j];
      in.dvy = v[2 * i + 1] - v[2 * j + 1];
    }
    in.ri = r[i];
    in.rj = r[j];
    if constexpr (Fric) {
      in.wi = w[i];
      in.wj = w[j];
      in.hist = hist[k];
    }
    in.sqrt_meff = sm[k];
    in.mu = at_rest.mu;
    const detail::ContactForce f =
        detail::contactLaw<Damp, Fric, false, detail::BodyArithmetic>(in, at_rest);
    normal[k] = touch ? 0.5 * f.elastic * in.overlap : 0.0;
    // The dashpot's part is nonzero only while approaching (n·Δv < 0).
    if constexpr (Damp) damping[k] = touch ? -f.damping * f.vn : 0.0;
    if constexpr (Fric) {
      tangential[k] = touch ? 0.5 * at_rest.kt * in.hist * in.hist : 0.0;
      sliding[k] = touch ? f.ft * f.vt : 0.0;
    }
    if constexpr (Coh) cohesive[k] = touch ? at_rest.fc * (dist - sum_r - at_rest.debond) : 0.0;
  }
}

template <bool Damp, bool Fric, bool Coh>
void addPairs(const Particles& p, const NeighborList& nl, const ContactCoefficients& at_rest,
              EnergySnapshot& s) {
  PairEnergies b;
  const std::size_t m = nl.nb.size();
  for (std::size_t k0 = 0; k0 < m; k0 += kBlock) {
    const std::size_t len = std::min(kBlock, m - k0);
    pairBlock<Damp, Fric, Coh>(p, nl, at_rest, k0, len, b);
    for (std::size_t e = 0; e < len; ++e) {
      s.normal_spring += b.normal[e];
      if constexpr (Damp) s.damping_power += b.damping[e];
      if constexpr (Fric) {
        s.tangential_spring += b.tangential[e];
        s.tangential_power += b.sliding[e];
      }
      if constexpr (Coh) s.cohesive += b.cohesive[e];
    }
  }
}

template <bool Damp, bool Fric>
void addContacts(const Particles& p, const NeighborList& nl, const ContactCoefficients& c,
                 bool coh, EnergySnapshot& s) {
  ContactCoefficients at_rest = c;
  at_rest.dt = 0.0;
  if (coh)
    addPairs<Damp, Fric, true>(p, nl, at_rest, s);
  else
    addPairs<Damp, Fric, false>(p, nl, at_rest, s);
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

// The per-contact force law shared by the particle, wall and root kernels:
// a compile-time composition of the optional effects (private to the core).
#pragma once

#include <cmath>

#include "rhizodem/core/contact_law.h"

namespace rhizodem {
namespace detail {

// One contact between body i (radius ri, inverse mass imi) and either a
// particle j or a wall (imj = 0, rj = 0, vj = 0, wj = 0). n points from j to i,
// gap = δ_n. Returns the force on i along n and t, and updates `hist`.
template <bool Damp, bool Fric, bool Coh>
inline void contactForce(double gap, double nx, double ny, double dvx, double dvy, double ri,
                         double rj, double wi, double wj, double inv_msum, double mu,
                         double fc, const ContactCoefficients& c, double& hist, double& fn,
                         double& ft, ForceStats& s) {
  const double tx = -ny, ty = nx;
  const double vn = dvx * nx + dvy * ny;
  fn = 0.0;
  double sqrt_meff = 0.0;
  if constexpr (Damp) sqrt_meff = 1.0 / std::sqrt(inv_msum);
  if (gap < 0.0) {
    fn = -c.kn * gap;
    if constexpr (Damp)
      if (vn < 0.0) fn -= c.damp_n * sqrt_meff * vn;
  }
  ft = 0.0;
  if constexpr (Fric) {
    const double vt = dvx * tx + dvy * ty - (ri * wi + rj * wj);
    hist += vt * c.dt;
    double trial = -c.kt * hist;
    if constexpr (Damp) trial -= c.damp_t * sqrt_meff * vt;
    const double lim = mu * fn;
    if (std::fabs(trial) >= lim) {
      ft = std::copysign(lim, trial);
      hist = -ft / c.kt;
      ++s.sliding;
    } else {
      ft = trial;
    }
    ++s.friction_evals;
  }
  if constexpr (Coh) {
    fn -= fc;
    ++s.cohesion_evals;
  }
}

// The same law, for the contact reports: the parts of the force apart and
// nothing changed. With `pass` the inputs are those of a force pass that is
// about to run (half-step velocities, the springs before its increment), and
// the parts are that pass's; without it the law is read off the state after
// a pass: the elastic force and the spring's −K_t·δ_t (the dashpots depend on
// the velocities the pass saw and are left out). sqrt_meff: √m_eff of the
// contact (the kernels' own: the pair list's, or 1/√(Σ 1/m)). Cohesion is
// the caller's (pairs only).
struct ContactParts {
  double elastic = 0, damping = 0, tangential = 0;
  bool sliding = false;
};

inline ContactParts contactParts(bool damp, bool fric, bool pass, double gap, double nx, double ny,
                                 double dvx, double dvy, double ri, double rj, double wi,
                                 double wj, double sqrt_meff, double mu,
                                 const ContactCoefficients& c, double hist) {
  ContactParts out;
  if (gap < 0.0) out.elastic = -c.kn * gap;
  const double vn = dvx * nx + dvy * ny;
  if (pass && damp && gap < 0.0 && vn < 0.0) out.damping = -c.damp_n * sqrt_meff * vn;
  if (!fric) return out;
  if (!pass) {
    out.tangential = -c.kt * hist;
    return out;
  }
  const double vt = -dvx * ny + dvy * nx - (ri * wi + rj * wj);
  const double h = hist + vt * c.dt;
  double trial = -c.kt * h;
  if (damp) trial -= c.damp_t * sqrt_meff * vt;
  const double lim = mu * (out.elastic + out.damping);
  out.sliding = std::fabs(trial) >= lim;
  out.tangential = out.sliding ? std::copysign(lim, trial) : trial;
  return out;
}

}  // namespace detail
}  // namespace rhizodem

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

}  // namespace detail
}  // namespace rhizodem

// The per-contact force law of docs/MODEL.md §3.2–§3.5, the one definition
// that the particle-pair loop's lanes, the walls, the root contacts and the
// contact reports call (private to the core). A compile-time composition of
// the optional effects: an effect that is off has no code.
#pragma once

#include <algorithm>
#include <cmath>

#include "rhizodem/core/contact_law.h"

namespace rhizodem {
namespace detail {

// √m_eff from 1/m_i + 1/m_j (docs/MODEL.md §3.1): 0 when both are immobile,
// so that such a contact has no dashpot (the one guard of all contacts).
inline double sqrtEffectiveMass(double inv_mass_sum) {
  return inv_mass_sum > 0.0 ? 1.0 / std::sqrt(inv_mass_sum) : 0.0;
}

// Where the callers' arithmetic still differs, kept so that no result changes
// (each choice differs from the other in the last bit only). The law is one;
// these say where its products are fused and how it divides:
// - fuse_normal_y: n·Δv as fma(Δv_y, n_y, Δv_x n_x), where the compiler had
//   fused the second product; else fma(Δv_x, n_x, Δv_y n_y) (the pair loop);
// - reset_by_division: a sliding spring is set back to the cap as
//   δ_t = −f_t/K_t; else as −f_t·(1/K_t) (ContactCoefficients::inv_kt);
// - cap_from_parts: the Coulomb cap is μ times the sum of the rounded elastic
//   and damping parts (a report gives both), where the kernels fuse the
//   dashpot's product into the sum; the spring is then not advanced.
struct PairArithmetic {  // the particle-pair loop
  static constexpr bool fuse_normal_y = false, reset_by_division = false, cap_from_parts = false;
};
struct BodyArithmetic {  // disks against the walls; root–disk, root–wall, root–root
  static constexpr bool fuse_normal_y = true, reset_by_division = true, cap_from_parts = false;
};
struct ReportArithmetic {  // the contact reports of a pass
  static constexpr bool fuse_normal_y = true, reset_by_division = false, cap_from_parts = true;
};

// One contact between body i and j (a particle, a wall or a root body: a
// wall or the root side has rj = wj = 0 and its velocity in dv).
struct ContactInput {
  double overlap = 0;         // max(−δ_n, 0) [m]
  double nx = 0, ny = 0;      // n, from j to i
  double dvx = 0, dvy = 0;    // v_i − v_j at the contact
  double ri = 0, rj = 0;      // lever arms of the spins
  double wi = 0, wj = 0;      // spins
  double sqrt_meff = 0;       // sqrtEffectiveMass (or the pair list's)
  double mu = 0;              // Coulomb coefficient
  double hist = 0;            // δ_t, committed
};

struct ContactForce {
  double elastic = 0;   // f_n^e = K_n·overlap
  double damping = 0;   // f_n^d, 0 unless overlapping and approaching
  double fn = 0;        // f_n^e + f_n^d (fused) − f_c: along n, on i
  double ft = 0;        // along t = n^⊥, on i
  double hist = 0;      // δ_t advanced, truncated when sliding (not in reports)
  bool slide = false;   // at the Coulomb cap
  double vn = 0;        // n·Δv, with damping (the energy budget's dashpot power)
  double vt = 0;        // t·Δv − spins, with friction (its sliding power)
};

// The law, without branches (selects only), so that the pair loop's lanes
// vectorize. Products are fused (std::fma) exactly where GCC fused them in
// the codes of the law this one replaces (-ffp-contract=fast): the compiler
// fuses no other, since every product left that feeds a sum has another use
// too (a product, a store), so every caller gets the same bits in any
// context.
template <bool Damp, bool Fric, bool Coh, class Arith>
inline ContactForce contactLaw(const ContactInput& in, const ContactCoefficients& c) {
  ContactForce out;
  out.elastic = c.kn * in.overlap;
  double fn = out.elastic;
  if constexpr (Damp) {
    const double vn = Arith::fuse_normal_y ? std::fma(in.dvy, in.ny, in.dvx * in.nx)
                                           : std::fma(in.dvx, in.nx, in.dvy * in.ny);
    // The approach speed while overlapping, as a product by the test's 0 or
    // 1 (the same value, sign of zero included): with a select here GCC 12
    // left the pair loop without friction unvectorized.
    const double approach = std::min(vn, 0.0) * (in.overlap > 0.0);
    const double damp_n = c.damp_n * in.sqrt_meff;
    out.damping = approach < 0.0 ? -damp_n * approach : 0.0;
    fn = std::fma(-damp_n, approach, c.kn * in.overlap);
    out.vn = vn;
  }
  if constexpr (Fric) {
    const double spin = std::fma(in.ri, in.wi, in.rj * in.wj);
    const double vt = std::fma(-in.dvx, in.ny, in.dvy * in.nx) - spin;
    out.vt = vt;
    double h = std::fma(vt, c.dt, in.hist);
    double trial = -c.kt * h;
    if constexpr (Damp) trial = std::fma(-c.kt, h, -(c.damp_t * in.sqrt_meff * vt));
    // With cap_from_parts the sum of the two parts is not fused: the elastic
    // part's product is also the report's (stored), the damping part a select.
    const double lim = in.mu * (Arith::cap_from_parts ? out.elastic + out.damping : fn);
    out.ft = std::clamp(trial, -lim, lim);
    out.slide = std::fabs(trial) >= lim;
    if constexpr (!Arith::cap_from_parts) {
      if constexpr (Arith::reset_by_division)
        out.hist = out.slide ? -out.ft / c.kt : h;
      else
        out.hist = out.slide ? -out.ft * c.inv_kt : h;
    }
  }
  // Without damping and friction the spring's product feeds only the
  // cohesion, and the compiler fused the two.
  if constexpr (Coh) fn = Damp || Fric ? fn - c.fc : std::fma(c.kn, in.overlap, -c.fc);
  out.fn = fn;
  return out;
}

// The law for the contact reports, effects known at run time, cohesionless
// (a report gives the adhesion apart). With `pass` the inputs are those of a
// force pass about to run (half-step velocities, the springs before its
// increment) and the parts are that pass's: the same instantiations, in the
// reports' arithmetic. Without it the law is read off the state after a pass:
// the elastic force and the spring's −K_t·δ_t (the dashpots depend on the
// velocities the pass saw and are left out).
inline ContactForce reportLaw(bool pass, bool damp, bool fric, const ContactInput& in,
                              const ContactCoefficients& c) {
  using A = ReportArithmetic;
  if (!pass) {
    ContactForce out = contactLaw<false, false, false, A>(in, c);
    if (fric) out.ft = -c.kt * in.hist;
    return out;
  }
  if (damp)
    return fric ? contactLaw<true, true, false, A>(in, c)
                : contactLaw<true, false, false, A>(in, c);
  return fric ? contactLaw<false, true, false, A>(in, c)
              : contactLaw<false, false, false, A>(in, c);
}

}  // namespace detail
}  // namespace rhizodem

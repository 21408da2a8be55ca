// Contact force kernels, one instantiation per combination of the optional
// contact effects (damping, friction, cohesion).
// Every kernel reads the committed spring histories (NeighborList::hist,
// wall_hist) and writes the advanced ones to the trial buffers (hist_trial,
// wall_hist_trial); the step commits them (NeighborList::commitHistories).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact_force.h"
#include "rhizodem/core/contact_law.h"

namespace rhizodem {
namespace {

// Particle pairs (the law of docs/MODEL.md §3.1-3.5, §3.7), for every effect
// set: one flat loop over the neighbor list (no row ends to mispredict), in
// blocks of kBlock entries and two passes per block. The first evaluates every
// entry, touching or not, with selects instead of branches: what flips at
// random from step to step in a packing at rest (touching or not, approaching
// or not, sticking or slipping) would defeat the branch predictor with tens of
// thousands of contacts (docs/PERFORMANCE.md: ~2x at N = 24000), and without
// branches the compiler vectorizes the pass (the square root and division of 4
// entries at once). Each lane calls the one law (contact_force.h: contactLaw,
// in PairArithmetic). Its results go to a small buffer. The second pass adds
// them to the bodies in entry order, so the sums are those of one loop that
// adds each touching pair in turn: an entry that does not touch adds −0.0,
// which changes no value. An effect that is off has no code in either pass:
// without damping no dashpot (nor √m_eff), without friction no spin,
// tangential spring or torque. The products are fused (std::fma here and in
// the law) exactly where the compiler fused them in that one loop, written
// with branches (-ffp-contract=fast): a vectorized loop would otherwise fuse
// other ones and change the last bits.
constexpr std::size_t kBlock = 256;

struct PairBlock {
  double fx[kBlock], fy[kBlock], ft[kBlock], gap[kBlock];
};

template <bool Damp, bool Fric, bool Coh>
void evaluatePairs(const Particles& p, NeighborList& nl, const ContactCoefficients& c,
                   std::size_t k0, std::size_t len, PairBlock& out, std::int64_t& contacts,
                   std::int64_t& sliding) {
  const double* __restrict x = p.x.data();
  const double* __restrict v = p.v.data();
  const double* __restrict w = p.omega.data();
  const double* __restrict r = p.radius.data();
  const int* __restrict pi = nl.pair_i.data() + k0;
  const int* __restrict pj = nl.nb.data() + k0;
  const double* __restrict sm = nl.sqrt_meff.data() + k0;
  const double* __restrict hist = nl.hist.data() + k0;
  double* __restrict trial_hist = nl.hist_trial.data() + k0;
  double* __restrict ofx = out.fx;
  double* __restrict ofy = out.fy;
  double* __restrict oft = out.ft;
  double* __restrict ogap = out.gap;
  const double reach_extra = Coh ? c.debond : 0.0;
  std::int64_t touching = 0, slipping = 0;
  // The springs written here are not the positions read (restrict is lost
  // when this function is inlined).
#pragma GCC ivdep
  for (std::size_t k = 0; k < len; ++k) {
    const int i = pi[k], j = pj[k];
    const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
    const double sum_r = r[i] + r[j];
    const double reach = sum_r + reach_extra;
    const double d2 = std::fma(dx, dx, dy * dy);
    const bool touch = d2 < reach * reach;
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    const double nx = dx * inv_d, ny = dy * inv_d;
    const double gap = d - sum_r;
    detail::ContactInput in;
    in.overlap = std::max(-gap, 0.0);
    in.nx = nx;
    in.ny = ny;
    in.dvx = v[2 * i] - v[2 * j];
    in.dvy = v[2 * i + 1] - v[2 * j + 1];
    in.ri = r[i];
    in.rj = r[j];
    in.wi = w[i];
    in.wj = w[j];
    in.sqrt_meff = sm[k];
    in.mu = c.mu;
    in.hist = hist[k];
    const detail::ContactForce law =
        detail::contactLaw<Damp, Fric, Coh, detail::PairArithmetic>(in, c);
    double fx, fy;
    if constexpr (Fric) {
      trial_hist[k] = touch ? law.hist : 0.0;
      slipping += touch & law.slide;
      fx = std::fma(law.fn, nx, -(law.ft * ny));
      fy = std::fma(law.fn, ny, law.ft * nx);
      oft[k] = touch ? law.ft : 0.0;
    } else {
      fx = law.fn * nx;
      fy = law.fn * ny;
    }
    ofx[k] = touch ? fx : -0.0;
    ofy[k] = touch ? fy : -0.0;
    ogap[k] = touch ? gap : HUGE_VAL;
    touching += touch;
  }
  contacts += touching;
  sliding += slipping;
}

template <bool Damp, bool Fric, bool Coh>
void pairForces(Particles& p, NeighborList& nl, const ContactCoefficients& c, ForceStats& s) {
  double* __restrict f = p.f.data();
  double* __restrict tq = p.torque.data();
  const double* __restrict r = p.radius.data();
  const int* __restrict pi = nl.pair_i.data();
  const int* __restrict pj = nl.nb.data();
  const std::size_t m = nl.nb.size();
  double min_gap = s.min_gap;
  std::size_t worst = m;
  std::int64_t contacts = 0, sliding = 0;
  PairBlock b;
  for (std::size_t k0 = 0; k0 < m; k0 += kBlock) {
    const std::size_t len = std::min(kBlock, m - k0);
    evaluatePairs<Damp, Fric, Coh>(p, nl, c, k0, len, b, contacts, sliding);
    for (std::size_t e = 0; e < len; ++e) {
      const std::size_t k = k0 + e;
      const int i = pi[k], j = pj[k];
      const double fx = b.fx[e], fy = b.fy[e];
      f[2 * i] += fx;
      f[2 * i + 1] += fy;
      f[2 * j] -= fx;
      f[2 * j + 1] -= fy;
      if constexpr (Fric) {
        tq[i] = std::fma(-r[i], b.ft[e], tq[i]);
        tq[j] = std::fma(-r[j], b.ft[e], tq[j]);
      }
    }
    // The block's most negative gap, in four independent lanes (vectorized:
    // one running minimum over the entries in order is a chain of dependent
    // compares), and its first entry only when it is a new minimum: the entry
    // that running minimum would have kept.
    double lane[4] = {HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL};
    std::size_t e = 0;
    for (; e + 4 <= len; e += 4)
      for (int l = 0; l < 4; ++l) lane[l] = b.gap[e + l] < lane[l] ? b.gap[e + l] : lane[l];
    double block_min = HUGE_VAL;
    for (; e < len; ++e) block_min = b.gap[e] < block_min ? b.gap[e] : block_min;
    for (double g : lane) block_min = g < block_min ? g : block_min;
    if (block_min < min_gap) {  // rare: a new largest overlap
      e = 0;
      while (!(b.gap[e] == block_min)) ++e;
      min_gap = b.gap[e];
      worst = k0 + e;
    }
  }
  s.pair_contacts += contacts;
  if constexpr (Fric) {
    s.sliding += sliding;
    s.friction_evals += contacts;
  }
  if constexpr (Coh) s.cohesion_evals += contacts;
  if (worst < m) {
    s.worst_i = pi[worst];
    s.worst_j = BodyId::particle(pj[worst]);
  }
  s.min_gap = min_gap;
}

template <bool Damp, bool Fric, bool Coh>
void pairAndWallForces(Particles& p, NeighborList& nl, const ContactCoefficients& c,
                       ForceStats& s) {
  pairForces<Damp, Fric, Coh>(p, nl, c, s);
  double* __restrict f = p.f.data();
  double* __restrict tq = p.torque.data();
  const double* __restrict x = p.x.data();
  const double* __restrict v = p.v.data();
  const double* __restrict w = p.omega.data();
  const double* __restrict r = p.radius.data();
  double min_gap = s.min_gap;
  const double* __restrict im = p.inv_mass.data();
  // Walls (docs/MODEL.md §3.6): infinite mass, frictional, cohesionless; the
  // same law, with branches (few contacts).
  for (const WallCandidate& wc : nl.walls) {
    const int i = wc.i;
    double nx = 0, ny = 0, gap = 0;
    switch (wc.wall) {
      case kFloor: nx = 0; ny = 1; gap = x[2 * i + 1] - r[i]; break;
      case kLeftWall: nx = 1; ny = 0; gap = x[2 * i] - r[i]; break;
      default: nx = -1; ny = 0; gap = c.box_width - x[2 * i] - r[i]; break;
    }
    const std::size_t e = 3 * static_cast<std::size_t>(i) + wc.wall;
    if (gap >= 0.0) {
      nl.wall_hist_trial[e] = 0.0;
      continue;
    }
    if (gap < min_gap) {
      min_gap = gap;
      s.worst_i = i;
      s.worst_j = BodyId::wall(wc.wall);
    }
    detail::ContactInput in;
    in.overlap = -gap;
    in.nx = nx;
    in.ny = ny;
    in.dvx = v[2 * i];
    in.dvy = v[2 * i + 1];
    in.ri = r[i];
    in.wi = w[i];
    if constexpr (Damp) in.sqrt_meff = detail::sqrtEffectiveMass(im[i]);
    in.mu = c.mu_wall;
    in.hist = nl.wall_hist[e];
    const detail::ContactForce law =
        detail::contactLaw<Damp, Fric, false, detail::BodyArithmetic>(in, c);
    const double fn = law.fn, ft = law.ft;
    nl.wall_hist_trial[e] = Fric ? law.hist : in.hist;
    if constexpr (Fric) {
      s.sliding += law.slide;
      ++s.friction_evals;
    }
    f[2 * i] += fn * nx - ft * ny;
    f[2 * i + 1] += fn * ny + ft * nx;
    if constexpr (Fric) tq[i] -= r[i] * ft;
    ++s.wall_contacts;
  }
  s.min_gap = min_gap;
}

template <bool D, bool F, bool C>
constexpr ForceKernel kernel() {
  return &pairAndWallForces<D, F, C>;
}

}  // namespace

ForceKernel forceKernelFor(EffectSet e) {
  static constexpr ForceKernel table[8] = {
      kernel<false, false, false>(), kernel<true, false, false>(), kernel<false, true, false>(),
      kernel<true, true, false>(),   kernel<false, false, true>(), kernel<true, false, true>(),
      kernel<false, true, true>(),   kernel<true, true, true>(),
  };
  const int idx = (e.has(Effect::Damping) ? 1 : 0) | (e.has(Effect::Friction) ? 2 : 0) |
                  (e.has(Effect::Cohesion) ? 4 : 0);
  return table[idx];
}

}  // namespace rhizodem

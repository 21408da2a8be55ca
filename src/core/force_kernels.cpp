// Contact force kernels, one instantiation per combination of the optional
// contact effects (damping, friction, cohesion).
// Every kernel reads the committed spring histories (NeighborList::hist,
// wall_hist) and writes the advanced ones to the trial buffers (hist_trial,
// wall_hist_trial); the step commits them (NeighborList::commitHistories).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "contact_force.h"
#include "rhizodem/core/contact_law.h"

namespace rhizodem {
namespace {

// Particle pairs (the law of docs/MODEL.md §3.1-3.5, §3.7), for every effect
// set: one flat loop over the neighbor list's active entries (the pairs it
// has not set aside, docs/MODEL.md §4.3; no row ends to mispredict), in
// blocks of kBlock entries and three passes per block.
// - A gather copies each entry's inputs into the block's columns. Four
//   entries at a time it loads each body's (x, y) and (v_x, v_y) as pairs and
//   its (R, ω) from a packed copy made at the start of the pass, takes the
//   differences of a pair at once and transposes the four entries' rows into
//   columns: the differences the lanes used to take value by value, with a
//   few loads and shuffles instead of a scalar load and insert per value.
// - The second pass evaluates every entry, touching or not, from the columns
//   (contiguous loads only), with selects instead of branches: what flips at
//   random from step to step in a packing at rest (touching or not,
//   approaching or not, sticking or slipping) would defeat the branch
//   predictor with tens of thousands of contacts (docs/PERFORMANCE.md: ~2x at
//   N = 24000), and without branches the compiler vectorizes the pass (the
//   square root and division of 4 entries at once). Each lane calls the one
//   law (contact_force.h: contactLaw, in PairArithmetic). Its results go to
//   the block.
// - The third adds them to the bodies in entry order, so the sums are those
//   of one loop that adds each touching pair in turn: an entry that does not
//   touch adds −0.0, which changes no value. A body's (f_x, f_y) is one
//   two-lane vector there (one load, add and store per body; the same sums,
//   component by component).
// An effect that is off has no code in the passes: without damping no
// dashpot (nor √m_eff), without friction no spin, tangential spring or
// torque. The products are fused (std::fma here and in the law) exactly where
// the compiler fused them in one loop written with branches
// (-ffp-contract=fast): a vectorized loop would otherwise fuse other ones and
// change the last bits.
constexpr std::size_t kBlock = 128;

struct PairBlock {
  // The gathered inputs of entry k0 + e (i = pair_i, j = nb).
  alignas(64) double dx[kBlock], dy[kBlock], dvx[kBlock], dvy[kBlock];
  alignas(64) double ri[kBlock], rj[kBlock], wi[kBlock], wj[kBlock];
  // The second pass's results.
  alignas(64) double fx[kBlock], fy[kBlock], ft[kBlock], gap[kBlock];
};

// Vectors of 2 and 4 doubles (the GCC and Clang vector extensions).
using Lanes2 = double __attribute__((vector_size(16)));
using Lanes4 = double __attribute__((vector_size(32)));

template <class V>
inline V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class V>
inline void store(double* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}

// The packed copy of (R, ω), disk i at 2i. `scratch` keeps its capacity
// from pass to pass.
const double* packSpins(const Particles& p, std::vector<double>& scratch) {
  const std::size_t n = p.size();
  scratch.resize(2 * n);
  double* __restrict q = scratch.data();
  const double* __restrict r = p.radius.data();
  const double* __restrict w = p.omega.data();
  for (std::size_t i = 0; i < n; ++i) {
    q[2 * i] = r[i];
    q[2 * i + 1] = w[i];
  }
  return q;
}

// Four rows of four lanes into four columns: cL holds lane L of r0 … r3.
inline void transpose4(const Lanes4& r0, const Lanes4& r1, const Lanes4& r2, const Lanes4& r3,
                       Lanes4& c0, Lanes4& c1, Lanes4& c2, Lanes4& c3) {
  const Lanes4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6);
  const Lanes4 t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
  const Lanes4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6);
  const Lanes4 t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  c0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  c1 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  c2 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  c3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

// The inputs of `len` entries (their i in pi, j in pj) into the block. With
// friction, (R, ω) come from the packed copy `rw` (disk i at 2i); without it
// only R is read, from `r`, and the spin columns are left unwritten.
template <bool Fric>
void gatherPairs(const double* __restrict x, const double* __restrict v,
                 const double* __restrict rw, const double* __restrict r,
                 const int* __restrict pi, const int* __restrict pj, std::size_t len,
                 PairBlock& b) {
  std::size_t e = 0;
  for (; e + 4 <= len; e += 4) {
    Lanes4 d[4], s[4];
    for (std::size_t l = 0; l < 4; ++l) {
      const std::size_t i = static_cast<std::size_t>(pi[e + l]);
      const std::size_t j = static_cast<std::size_t>(pj[e + l]);
      const Lanes2 dxy = load<Lanes2>(x + 2 * i) - load<Lanes2>(x + 2 * j);
      const Lanes2 dv = load<Lanes2>(v + 2 * i) - load<Lanes2>(v + 2 * j);
      d[l] = __builtin_shufflevector(dxy, dv, 0, 1, 2, 3);
      if constexpr (Fric) {
        s[l] = __builtin_shufflevector(load<Lanes2>(rw + 2 * i), load<Lanes2>(rw + 2 * j), 0, 1,
                                       2, 3);
      } else {
        b.ri[e + l] = r[i];
        b.rj[e + l] = r[j];
      }
    }
    Lanes4 c0, c1, c2, c3;
    transpose4(d[0], d[1], d[2], d[3], c0, c1, c2, c3);
    store(b.dx + e, c0);
    store(b.dy + e, c1);
    store(b.dvx + e, c2);
    store(b.dvy + e, c3);
    if constexpr (Fric) {
      transpose4(s[0], s[1], s[2], s[3], c0, c1, c2, c3);
      store(b.ri + e, c0);
      store(b.wi + e, c1);
      store(b.rj + e, c2);
      store(b.wj + e, c3);
    }
  }
  for (; e < len; ++e) {
    const std::size_t i = static_cast<std::size_t>(pi[e]);
    const std::size_t j = static_cast<std::size_t>(pj[e]);
    b.dx[e] = x[2 * i] - x[2 * j];
    b.dy[e] = x[2 * i + 1] - x[2 * j + 1];
    b.dvx[e] = v[2 * i] - v[2 * j];
    b.dvy[e] = v[2 * i + 1] - v[2 * j + 1];
    if constexpr (Fric) {
      b.ri[e] = rw[2 * i];
      b.wi[e] = rw[2 * i + 1];
      b.rj[e] = rw[2 * j];
      b.wj[e] = rw[2 * j + 1];
    } else {
      b.ri[e] = r[i];
      b.rj[e] = r[j];
    }
  }
}

template <bool Damp, bool Fric, bool Coh>
void evaluatePairs(const NeighborList& nl, const ContactCoefficients& c, std::size_t k0,
                   std::size_t len, PairBlock& b, double* trial_hist_all, std::int64_t& contacts,
                   std::int64_t& sliding) {
  const double* __restrict dxs = b.dx;
  const double* __restrict dys = b.dy;
  const double* __restrict dvxs = b.dvx;
  const double* __restrict dvys = b.dvy;
  const double* __restrict ris = b.ri;
  const double* __restrict rjs = b.rj;
  const double* __restrict wis = b.wi;
  const double* __restrict wjs = b.wj;
  const double* __restrict sm = nl.sqrt_meff.data() + k0;
  const double* __restrict hist = nl.hist.data() + k0;
  double* __restrict trial_hist = trial_hist_all + k0;
  double* __restrict ofx = b.fx;
  double* __restrict ofy = b.fy;
  double* __restrict oft = b.ft;
  double* __restrict ogap = b.gap;
  const double reach_extra = Coh ? c.debond : 0.0;
  std::int64_t touching = 0, slipping = 0;
  // The springs written here are not the inputs read (restrict is lost when
  // this function is inlined).
#pragma GCC ivdep
  for (std::size_t k = 0; k < len; ++k) {
    const double dx = dxs[k], dy = dys[k];
    const double sum_r = ris[k] + rjs[k];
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
    in.dvx = dvxs[k];
    in.dvy = dvys[k];
    in.ri = ris[k];
    in.rj = rjs[k];
    if constexpr (Fric) {
      in.wi = wis[k];
      in.wj = wjs[k];
    }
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
  const int* __restrict pi = nl.pair_i.data();
  const int* __restrict pj = nl.nb.data();
  const std::size_t m = nl.nb.size();
  const double* rw = Fric ? packSpins(p, nl.pack_scratch) : nullptr;
  double min_gap = s.min_gap;
  std::size_t worst = m;
  std::int64_t contacts = 0, sliding = 0;
  PairBlock b;
  for (std::size_t k0 = 0; k0 < m; k0 += kBlock) {
    const std::size_t len = std::min(kBlock, m - k0);
    gatherPairs<Fric>(p.x.data(), p.v.data(), rw, p.radius.data(), pi + k0, pj + k0, len, b);
    evaluatePairs<Damp, Fric, Coh>(nl, c, k0, len, b, nl.hist_trial.data(), contacts, sliding);
    for (std::size_t e = 0; e < len; ++e) {
      const std::size_t k = k0 + e;
      // Unsigned, so that 2i is one address computation (no sign extension).
      const auto i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
      const Lanes2 fxy = {b.fx[e], b.fy[e]};
      store(f + 2 * i, load<Lanes2>(f + 2 * i) + fxy);
      store(f + 2 * j, load<Lanes2>(f + 2 * j) - fxy);
      if constexpr (Fric) {
        tq[i] = std::fma(-b.ri[e], b.ft[e], tq[i]);
        tq[j] = std::fma(-b.rj[e], b.ft[e], tq[j]);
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

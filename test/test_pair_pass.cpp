// The particle-pair pass (src/core/force_kernels.cpp: a gather four entries at
// a time, the vectorized law, the sums in entry order) against the one law
// applied entry by entry in one plain loop, bit for bit, for every effect set.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <set>
#include <string>

#include "../src/core/contact_force.h"
#include "rhizodem/core/contact_law.h"
#include "test_util.h"

namespace rhizodem {
namespace {

namespace law = detail;

constexpr double kBox = 1.0;

ContactCoefficients coefficients() {
  ContactCoefficients c;
  c.kn = 1e6;
  c.kt = 8e5;
  c.inv_kt = 1.0 / c.kt;
  c.damp_n = 2 * 0.3 * std::sqrt(c.kn);
  c.damp_t = 2 * 0.3 * std::sqrt(c.kt);
  c.mu = 0.4;
  c.mu_wall = 0.4;
  c.fc = 0.02;
  c.debond = 5e-5;
  c.dt = 1e-6;
  c.box_width = kBox;
  return c;
}

// A jittered triangular patch of n disks (radii 0.8–1.2 mm), some pairs
// overlapping, some apart, with random velocities and spins, far from the
// walls.
Particles patch(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Particles p;
  p.resize(static_cast<std::size_t>(n));
  const int cols = 7;
  for (int i = 0; i < n; ++i) {
    const double r = 1e-3 * (1.0 + 0.2 * u(rng));
    const double x0 = 0.5 + 1.9e-3 * (i % cols) + ((i / cols) % 2) * 0.95e-3;
    const double y0 = 0.5 + 1.65e-3 * (i / cols);
    p.x(0, i) = x0 + 1e-4 * u(rng);
    p.x(1, i) = y0 + 1e-4 * u(rng);
    p.v(0, i) = 0.05 * u(rng);
    p.v(1, i) = 0.05 * u(rng);
    p.omega(i) = 20.0 * u(rng);
    p.setDisk(static_cast<std::size_t>(i), r, 2600);
  }
  return p;
}

struct Sums {
  Eigen::Matrix2Xd f;
  Eigen::VectorXd torque;
  std::vector<double> hist;
  std::int64_t contacts = 0, sliding = 0;
};

// The law entry by entry, adding each touching pair in turn. No product is
// fused here but by the explicit std::fma of the law and of the kernel.
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
template <bool Damp, bool Fric, bool Coh>
Sums reference(const Particles& p, const NeighborList& nl, const ContactCoefficients& c) {
  Sums s{p.f, p.torque, nl.hist, 0, 0};
  const double* x = p.x.data();
  const double* v = p.v.data();
  for (std::size_t k = 0; k < nl.nb.size(); ++k) {
    const int i = nl.pair_i[k], j = nl.nb[k];
    const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
    const double sum_r = p.radius[i] + p.radius[j];
    const double reach = sum_r + (Coh ? c.debond : 0.0);
    const double d2 = std::fma(dx, dx, dy * dy);
    if (!(d2 < reach * reach)) {
      if (Fric) s.hist[k] = 0.0;
      continue;
    }
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    const double nx = dx * inv_d, ny = dy * inv_d;
    const double gap = d - sum_r;
    law::ContactInput in;
    in.overlap = std::max(-gap, 0.0);
    in.nx = nx;
    in.ny = ny;
    in.dvx = v[2 * i] - v[2 * j];
    in.dvy = v[2 * i + 1] - v[2 * j + 1];
    in.ri = p.radius[i];
    in.rj = p.radius[j];
    in.wi = p.omega[i];
    in.wj = p.omega[j];
    in.sqrt_meff = nl.sqrt_meff[k];
    in.mu = c.mu;
    in.hist = nl.hist[k];
    const law::ContactForce f = law::contactLaw<Damp, Fric, Coh, law::PairArithmetic>(in, c);
    ++s.contacts;
    double fx = f.fn * nx, fy = f.fn * ny;
    if (Fric) {
      s.hist[k] = f.hist;
      s.sliding += f.slide;
      fx = std::fma(f.fn, nx, -(f.ft * ny));
      fy = std::fma(f.fn, ny, f.ft * nx);
      s.torque[i] = std::fma(-p.radius[i], f.ft, s.torque[i]);
      s.torque[j] = std::fma(-p.radius[j], f.ft, s.torque[j]);
    }
    s.f(0, i) += fx;
    s.f(1, i) += fy;
    s.f(0, j) -= fx;
    s.f(1, j) -= fy;
  }
  return s;
}
#pragma GCC pop_options

std::uint64_t bits(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

// Returns the list's length.
template <bool Damp, bool Fric, bool Coh>
std::size_t expectPassEqualsReference(int n, std::uint32_t seed) {
  Particles p = patch(n, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {  // the sums start from other forces
    p.f(0, i) = 1e-3 * u(rng);
    p.f(1, i) = 1e-3 * u(rng);
    p.torque(i) = 1e-7 * u(rng);
  }
  const ContactCoefficients c = coefficients();
  NeighborList nl;
  nl.configure(2e-4, Coh ? c.debond : 0.0, kBox);
  nl.build(p);
  // The whole list (a build sets the pairs that cannot touch aside): every
  // entry, touching or not, goes through the pass.
  nl.setState(nl.state(), p.size(), "the test's list");
  for (double& h : nl.hist) h = 2e-6 * u(rng);  // springs, some past the Coulomb cap
  nl.hist_trial = nl.hist;
  if (nl.nb.empty()) return 0;

  const Sums want = reference<Damp, Fric, Coh>(p, nl, c);
  EffectSet e = EffectSet().with(Effect::Elastic);
  if (Damp) e = e.with(Effect::Damping);
  if (Fric) e = e.with(Effect::Friction);
  if (Coh) e = e.with(Effect::Cohesion);
  ForceStats stats;
  forceKernelFor(e)(p, nl, c, stats);

  const std::string what = e.describe() + ", " + std::to_string(nl.nb.size()) + " entries";
  EXPECT_EQ(stats.pair_contacts, want.contacts) << what;
  if (Fric) {
    EXPECT_EQ(stats.sliding, want.sliding) << what;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(bits(p.f(0, i)), bits(want.f(0, i))) << "f_x of disk " << i << ", " << what;
    EXPECT_EQ(bits(p.f(1, i)), bits(want.f(1, i))) << "f_y of disk " << i << ", " << what;
    EXPECT_EQ(bits(p.torque(i)), bits(want.torque(i))) << "torque of disk " << i << ", " << what;
  }
  if (Fric) {
    for (std::size_t k = 0; k < nl.nb.size(); ++k)
      EXPECT_EQ(bits(nl.hist_trial[k]), bits(want.hist[k])) << "spring of entry " << k << ", " << what;
  }
  return nl.nb.size();
}

template <bool Damp, bool Fric, bool Coh>
void everySize() {
  // Lists of many lengths: more than one block of 128 entries, and gathers
  // that end on 0 … 3 entries after the last group of four.
  std::set<std::size_t> tails;
  std::size_t longest = 0;
  for (int n = 3; n <= 16; ++n)
    for (std::uint32_t seed : {1u, 2u}) {
      const std::size_t m = expectPassEqualsReference<Damp, Fric, Coh>(n, seed);
      if (m > 0) tails.insert(m % 4);
    }
  for (int n : {40, 90, 200}) longest = std::max(longest, expectPassEqualsReference<Damp, Fric, Coh>(n, 3));
  EXPECT_EQ(tails.size(), 4u) << "the lists did not end on every remainder of four";
  EXPECT_GT(longest, 256u) << "the lists did not fill several blocks";
}

TEST(PairPass, EqualsTheLawEntryByEntryForEveryEffectSet) {
  everySize<false, false, false>();
  everySize<true, false, false>();
  everySize<false, true, false>();
  everySize<true, true, false>();
  everySize<false, false, true>();
  everySize<true, false, true>();
  everySize<false, true, true>();
  everySize<true, true, true>();
}

// Setting aside the pairs that cannot touch (NeighborList::update) changes no
// bit of the forces, torques, contact counts or springs: the same steps with
// the whole list, while the disks move by various amounts below skin/2, some
// beyond their first bound (skin/32) and some only at some steps.
template <bool Damp, bool Fric, bool Coh>
void expectSettingAsideChangesNoBit() {
  const ContactCoefficients c = coefficients();
  const double skin = 4e-4;
  Particles p = patch(200, 9);
  NeighborList aside, whole;
  aside.configure(skin, Coh ? c.debond : 0.0, kBox);
  aside.build(p);
  EffectSet e = EffectSet().with(Effect::Elastic);
  if (Damp) e = e.with(Effect::Damping);
  if (Fric) e = e.with(Effect::Friction);
  if (Coh) e = e.with(Effect::Cohesion);
  const std::string what = e.describe();
  ASSERT_LT(aside.nb.size(), aside.listed()) << "nothing was set aside, " << what;
  whole.configure(skin, Coh ? c.debond : 0.0, kBox);
  whole.setState(aside.state(), p.size(), "the whole list");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Particles start = p;
  std::int64_t asides = 0;
  for (int step = 0; step < 60; ++step) {
    // Disk i drifts at its own speed: by step 60 the fastest have moved
    // 0.45 skin, the slowest not beyond skin/32.
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double reach = 0.45 * skin * (i % 10) / 9.0;
      p.x(0, i) = start.x(0, i) + reach * step / 60.0 * std::cos(0.7 * i);
      p.x(1, i) = start.x(1, i) + reach * step / 60.0 * std::sin(0.7 * i);
      p.v(0, i) = start.v(0, i) + 0.01 * u(rng);
      p.f(0, i) = 0.0;
      p.f(1, i) = 0.0;
      p.torque(i) = 0.0;
    }
    ASSERT_FALSE(aside.update(p, step)) << "moved beyond skin/2, " << what;
    Particles q = p;
    ForceStats sa, sw;
    forceKernelFor(e)(p, aside, c, sa);
    forceKernelFor(e)(q, whole, c, sw);
    aside.commitHistories();
    whole.commitHistories();
    EXPECT_EQ(sa.pair_contacts, sw.pair_contacts) << "step " << step << ", " << what;
    EXPECT_EQ(sa.sliding, sw.sliding) << "step " << step << ", " << what;
    EXPECT_EQ(bits(sa.min_gap), bits(sw.min_gap)) << "step " << step << ", " << what;
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(bits(p.f(0, i)), bits(q.f(0, i))) << "f_x of disk " << i << ", step " << step;
      EXPECT_EQ(bits(p.f(1, i)), bits(q.f(1, i))) << "f_y of disk " << i << ", step " << step;
      EXPECT_EQ(bits(p.torque(i)), bits(q.torque(i))) << "torque of disk " << i << ", step " << step;
    }
    const NeighborList::State a = aside.state(), w = whole.state();
    ASSERT_EQ(a.nb, w.nb) << "step " << step << ", " << what;
    for (std::size_t k = 0; k < a.hist.size(); ++k)
      EXPECT_EQ(bits(a.hist[k]), bits(w.hist[k])) << "spring of entry " << k << ", step " << step;
    asides = aside.set_asides;
  }
  EXPECT_GT(asides, 0) << "no disk went beyond its bound, " << what;
  EXPECT_LT(asides, 20) << "the pairs were set aside again at most steps, " << what;
}

TEST(PairPass, SettingPairsAsideChangesNoBit) {
  expectSettingAsideChangesNoBit<false, false, false>();
  expectSettingAsideChangesNoBit<true, true, false>();
  expectSettingAsideChangesNoBit<true, true, true>();
  expectSettingAsideChangesNoBit<false, true, true>();
}

}  // namespace
}  // namespace rhizodem

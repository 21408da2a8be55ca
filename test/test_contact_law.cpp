// The contact law against analytic answers (docs/MODEL.md §3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "../src/core/contact_force.h"
#include "rhizodem/core/errors.h"
#include "test_util.h"

namespace rhizodem {
namespace {

using test::disks;
using test::effects;
using test::sceneWith;

constexpr double kWide = 1.0;  // box far away from the bodies

// Restitution of approach-only damping: the compression phase is a damped
// oscillator, the restitution phase is undamped, so
// e = exp(−α arccos(α) / √(1 − α²)) (→ 1/e for α → 1).
double analyticRestitution(double a) {
  if (a >= 1.0) return std::exp(-1.0);
  return std::exp(-a * std::acos(a) / std::sqrt(1.0 - a * a));
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, BinaryCollisionMatchesApproachOnlyDamping) {
  const double alpha = GetParam();
  Scene s = sceneWith(effects({Effect::Damping}));
  s.contact.alpha_n = alpha;
  const double r = 1.5e-3;
  Particles p = disks({{0.5 - r - 1e-5, 0.5, r}, {0.5 + r + 1e-5, 0.5, r}});
  const double m_eff = p.mass[0] / 2;
  const double tc = M_PI * std::sqrt(m_eff / s.contact.kn);
  s.time.dt = tc / 50;
  const double v0 = 0.1;
  p.v(0, 0) = v0 / 2;
  p.v(0, 1) = -v0 / 2;
  Simulation sim(s, p, kWide);
  const auto steps = static_cast<std::int64_t>(4 * tc / s.time.dt);
  sim.run(steps);
  const double v_after = sim.particles().v(0, 1) - sim.particles().v(0, 0);
  EXPECT_NEAR(v_after / v0, analyticRestitution(alpha), 1e-2) << "alpha_n = " << alpha;
  EXPECT_EQ(sim.lastForceStats().pair_contacts, 0) << "the disks must have separated";
}

INSTANTIATE_TEST_SUITE_P(AlphaN, Restitution, ::testing::Values(0.0, 0.1, 0.3, 0.5, 0.8, 1.0));

// Kinetic + gravitational + spring energy of a scene without damping or friction.
double totalEnergy(const Simulation& sim) {
  const Particles& p = sim.particles();
  const double kn = sim.coefficients().kn, g = -sim.gravity().y(), w = sim.boxWidth();
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e += 0.5 * p.mass[i] * p.v.col(i).squaredNorm() + p.mass[i] * g * p.x(1, i);
    e += 0.25 * p.mass[i] * p.radius[i] * p.radius[i] * p.omega[i] * p.omega[i];
    for (double gap : {p.x(1, i) - p.radius[i], p.x(0, i) - p.radius[i], w - p.x(0, i) - p.radius[i]})
      if (gap < 0) e += 0.5 * kn * gap * gap;
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double gap = (p.x.col(i) - p.x.col(j)).norm() - p.radius[i] - p.radius[j];
      if (gap < 0) e += 0.5 * kn * gap * gap;
    }
  }
  return e;
}

struct EnergyRun {
  double worst;  // largest |E − E₀| / E₀ over the run
  std::int64_t contacts;
};

EnergyRun bouncingDisks(double safety) {
  Scene s = sceneWith(effects({Effect::Gravity}));
  s.time.safety = safety;
  Particles p;
  p.resize(24);
  for (int i = 0; i < 24; ++i) {
    p.x(0, i) = 0.004 + 0.0062 * (i % 6);
    p.x(1, i) = 0.004 + 0.0062 * (i / 6) + 0.0005 * (i % 3);
    p.setDisk(i, 1.5e-3 + 0.4e-3 * ((i * 7) % 5) / 4.0, 2600);
    p.v(0, i) = 0.05 * ((i * 13) % 7 - 3);
  }
  Simulation sim(s, p, 0.04);
  const double e0 = totalEnergy(sim);
  EnergyRun out{0.0, 0};
  const auto chunk = static_cast<std::int64_t>(0.5 / sim.dt() / 200);
  for (int k = 0; k < 200; ++k) {
    sim.run(chunk);
    out.contacts += sim.lastForceStats().pair_contacts + sim.lastForceStats().wall_contacts;
    out.worst = std::max(out.worst, std::fabs(totalEnergy(sim) - e0) / e0);
  }
  return out;
}

TEST(Energy, ConservedWithoutDampingOverManyCollisions) {
  // 24 disks bouncing in a box under gravity for 0.5 s, elastic contacts
  // only: no drift, the error stays at the level of one collision's.
  // (The trajectories are chaotic, so the error's size is a sample.)
  const EnergyRun run = bouncingDisks(0.1);
  EXPECT_GT(run.contacts, 100) << "the disks must collide for this test to mean anything";
  EXPECT_LT(run.worst, 5e-3) << "relative energy error at the default step";
}

// Largest relative energy error of one disk bouncing on the floor for 0.5 s,
// averaged over 8 drop heights: each bounce's error depends on where the
// contact starts within a step, so one height alone is a lucky or unlucky draw.
double bouncingDiskError(double safety) {
  double sum = 0;
  for (int h = 0; h < 8; ++h) {
    Scene s = sceneWith(effects({Effect::Gravity}));
    s.time.safety = safety;
    Simulation sim(s, disks({{0.5, 0.01 + 0.00037 * h, 1.5e-3}}), 1.0);
    const double e0 = totalEnergy(sim);
    double worst = 0;
    const auto chunk = std::max<std::int64_t>(1, static_cast<std::int64_t>(0.5 / sim.dt() / 2000));
    for (int k = 0; k < 2000; ++k) {
      sim.run(chunk);
      worst = std::max(worst, std::fabs(totalEnergy(sim) - e0) / e0);
    }
    sum += worst;
  }
  return sum / 8;
}

TEST(Energy, ErrorIsSecondOrderInTheStep) {
  const double coarse = bouncingDiskError(0.1), fine = bouncingDiskError(0.05);
  EXPECT_LT(coarse, 1e-2) << "about 20 bounces at the default step";
  EXPECT_GT(coarse / fine, 2.5) << "velocity Verlet: halving δt cuts the error ~4x ("
                                << coarse << " -> " << fine << ")";
}

// A disk resting on the floor under gravity tilted by θ (an inclined wall).
struct Incline {
  double vx_end, x_drift, accel;
};

Incline slideOnIncline(double theta, bool lock_spin, double mu) {
  Scene s = sceneWith(effects({Effect::Damping, Effect::Friction, Effect::Gravity}));
  s.contact.mu_wall = mu;
  const double r = 1.5e-3;
  Particles p = disks({{0.5, r - 2e-7, r}});
  if (lock_spin) p.inv_inertia[0] = 0.0;  // a sliding block, not a wheel
  Simulation sim(s, p, kWide);
  sim.setGravity(Eigen::Vector2d(0.0, -9.81));
  sim.run(static_cast<std::int64_t>(0.02 / sim.dt()));  // settle on the floor, untilted
  sim.setGravity(9.81 * Eigen::Vector2d(std::sin(theta), -std::cos(theta)));
  const double x0 = sim.particles().x(0, 0);
  const double T = 0.05;
  const auto steps = static_cast<std::int64_t>(T / sim.dt());
  sim.run(steps / 2);
  const double v_half = sim.particles().v(0, 0);
  sim.run(steps - steps / 2);
  const double v_end = sim.particles().v(0, 0);
  return {v_end, sim.particles().x(0, 0) - x0, (v_end - v_half) / (T / 2)};
}

TEST(Friction, LockedDiskSlidesAtTheFrictionAngleAndNotBefore) {
  const double mu = 0.4, crit = std::atan(mu), g = 9.81;
  const Incline below = slideOnIncline(crit - 0.02, true, mu);
  EXPECT_LT(std::fabs(below.vx_end), 1e-5) << "must stick below tan θ = μ";
  EXPECT_LT(std::fabs(below.x_drift), 1e-6) << "only the elastic creep of the tangential spring";
  for (double th : {crit + 0.02, crit + 0.2}) {
    const Incline above = slideOnIncline(th, true, mu);
    const double expected = g * (std::sin(th) - mu * std::cos(th));
    EXPECT_NEAR(above.accel, expected, 0.01 * expected + 1e-3) << "theta = " << th;
  }
}

TEST(Friction, FreeDiskRollsWithoutSlipUntilTanThetaIsThreeMu) {
  // For I = mR²/2 rolling needs f_t = (1/3) m g sin θ ≤ μ m g cos θ.
  const double mu = 0.1, g = 9.81;
  const double roll = std::atan(3 * mu) - 0.05, slip = std::atan(3 * mu) + 0.1;
  const Incline r = slideOnIncline(roll, false, mu);
  EXPECT_NEAR(r.accel, 2.0 / 3.0 * g * std::sin(roll), 0.01 * g * std::sin(roll));
  const Incline s = slideOnIncline(slip, false, mu);
  const double expected = g * (std::sin(slip) - mu * std::cos(slip));
  EXPECT_NEAR(s.accel, expected, 0.01 * expected);
}

// A disk hanging below a fixed one, held by adhesion f_c against a pull.
bool cohesivePairHolds(double pull_over_fc) {
  Scene s = sceneWith(effects({Effect::Damping, Effect::Cohesion, Effect::Gravity}));
  s.contact.cohesion_mg = 2.0;
  const double r = 1.5e-3;
  // Touching with a negligible overlap: no elastic kick at the start.
  Particles p = disks({{0.5, 0.5, r}, {0.5, 0.5 - 2 * r + 1e-9, r}});
  p.inv_mass[0] = 0.0;  // the upper disk is fixed
  p.inv_inertia[0] = 0.0;
  Simulation sim(s, p, kWide);
  // f_c = 2 ⟨m⟩ g = 2 m g: a gravity of k·2g pulls with k·f_c.
  sim.setGravity(Eigen::Vector2d(0.0, -9.81 * 2.0 * pull_over_fc));
  sim.run(static_cast<std::int64_t>(0.1 / sim.dt()));
  const double gap = (sim.particles().x.col(0) - sim.particles().x.col(1)).norm() - 2 * r;
  return gap < 0.0;
}

TEST(Cohesion, PairHoldsBelowTheAdhesionForceAndSeparatesAbove) {
  EXPECT_TRUE(cohesivePairHolds(0.9));
  EXPECT_FALSE(cohesivePairHolds(1.1));
}

TEST(Cohesion, DebondingDistanceKeepsAdhesionAfterSeparation) {
  Scene s = sceneWith(effects({Effect::Cohesion}));
  s.contact.cohesion_mg = 1.0;
  s.contact.debond_distance = 1e-4;
  const double r = 1.5e-3;
  // Two disks 50 µm apart (inside δ_c): adhesion pulls them together.
  Particles p = disks({{0.5, 0.5, r}, {0.5 + 2 * r + 5e-5, 0.5, r}});
  Simulation sim(s, p, kWide);
  EXPECT_LT(sim.particles().f(0, 1), 0.0);
  EXPECT_EQ(sim.lastForceStats().cohesion_evals, 1);
  // Beyond δ_c: nothing.
  Particles q = disks({{0.5, 0.5, r}, {0.5 + 2 * r + 2e-4, 0.5, r}});
  Simulation far(s, q, kWide);
  EXPECT_EQ(far.particles().f(0, 1), 0.0);
}

TEST(Torque, TangentialForceSpinsBothDisksTheSameWay) {
  Scene s = sceneWith(effects({Effect::Friction}));
  s.time.safety = 0.1;  // short enough steps that the pair still touches after 10
  const double r = 1.5e-3;
  Particles p = disks({{0.5, 0.5, r}, {0.5 + 2 * r - 1e-5, 0.5, r}});
  p.v(1, 0) = 0.01;  // disk 0 slides up along disk 1
  Simulation sim(s, p, kWide);
  sim.run(10);
  const Particles& q = sim.particles();
  // Friction opposes the relative sliding: disk 0 is pushed down, disk 1 up,
  // and both spin the same way (contact point between them), I = mR²/2.
  EXPECT_LT(q.f(1, 0), 0.0);
  EXPECT_GT(q.f(1, 1), 0.0);
  EXPECT_GT(q.torque[0] * q.torque[1], 0.0);
  // Torque = (contact point − centre) × force, contact point at −r n from
  // disk 0 and +r n from disk 1 (n from 1 to 0).
  const Eigen::Vector2d n = (q.x.col(0) - q.x.col(1)).normalized();
  const Eigen::Vector2d f0 = q.f.col(0);
  const double cross = n.x() * f0.y() - n.y() * f0.x();
  EXPECT_NEAR(q.torque[0], -r * cross, 1e-15);
  EXPECT_NEAR(q.torque[1], -r * cross, 1e-15);
}

// The one per-contact law (src/core/contact_force.h: contactLaw) on its own:
// what each effect adds, the one √m_eff guard, the Coulomb cap and the
// spring's reset, and that its arithmetic choices differ in the last bits
// only.
namespace law = rhizodem::detail;

ContactCoefficients lawCoefficients() {
  ContactCoefficients c;
  c.kn = 1e6;
  c.kt = 1e6;
  c.inv_kt = 1.0 / c.kt;
  c.damp_n = 2 * 0.3 * std::sqrt(c.kn);
  c.damp_t = 2 * 0.3 * std::sqrt(c.kt);
  c.fc = 0.05;
  c.dt = 1e-6;
  return c;
}

law::ContactInput approaching() {
  law::ContactInput in;
  in.overlap = 1e-5;
  in.nx = 0.6;
  in.ny = 0.8;
  in.dvx = -0.03;
  in.dvy = -0.01;
  in.ri = 1e-3;
  in.rj = 2e-3;
  in.wi = 0.4;
  in.wj = -0.1;
  in.sqrt_meff = 0.05;
  in.mu = 0.4;
  in.hist = 1e-6;
  return in;
}

TEST(OneLaw, AnEffectThatIsOffAddsNothing) {
  const ContactCoefficients c = lawCoefficients();
  const law::ContactInput in = approaching();
  const law::ContactForce e = law::contactLaw<false, false, false, law::PairArithmetic>(in, c);
  EXPECT_EQ(e.fn, c.kn * in.overlap);
  EXPECT_EQ(e.elastic, e.fn);
  EXPECT_EQ(e.damping, 0.0);
  EXPECT_EQ(e.ft, 0.0);
  EXPECT_EQ(e.hist, 0.0);
  EXPECT_FALSE(e.slide);
  const law::ContactForce d = law::contactLaw<true, false, false, law::PairArithmetic>(in, c);
  EXPECT_GT(d.damping, 0.0);  // approaching while overlapping
  EXPECT_NEAR(d.fn, d.elastic + d.damping, 1e-12 * d.fn);
  const law::ContactForce h = law::contactLaw<false, false, true, law::PairArithmetic>(in, c);
  EXPECT_NEAR(h.fn, e.fn - c.fc, 1e-12);
}

TEST(OneLaw, NoDashpotWhileSeparatingOrForTwoImmobileBodies) {
  const ContactCoefficients c = lawCoefficients();
  law::ContactInput in = approaching();
  in.dvx = -in.dvx;
  in.dvy = -in.dvy;
  const law::ContactForce s = law::contactLaw<true, false, false, law::BodyArithmetic>(in, c);
  EXPECT_EQ(s.damping, 0.0);
  EXPECT_EQ(s.fn, c.kn * in.overlap);
  EXPECT_EQ(law::sqrtEffectiveMass(0.0), 0.0);
  EXPECT_EQ(law::sqrtEffectiveMass(4.0), 0.5);
  in = approaching();
  in.sqrt_meff = law::sqrtEffectiveMass(0.0);
  const law::ContactForce f = law::contactLaw<true, true, false, law::BodyArithmetic>(in, c);
  EXPECT_EQ(f.fn, c.kn * in.overlap);
  EXPECT_TRUE(std::isfinite(f.ft));
}

TEST(OneLaw, SlidingCapsTheForceAndSetsTheSpringBack) {
  const ContactCoefficients c = lawCoefficients();
  law::ContactInput in = approaching();
  in.hist = 1e-3;  // K_t δ_t far above μ f_n
  for (const law::ContactForce& f :
       {law::contactLaw<true, true, false, law::PairArithmetic>(in, c),
        law::contactLaw<true, true, false, law::BodyArithmetic>(in, c)}) {
    EXPECT_TRUE(f.slide);
    EXPECT_NEAR(f.ft, -in.mu * f.fn, 1e-12 * f.fn);
    EXPECT_NEAR(c.kt * f.hist, -f.ft, 1e-12 * f.fn);
  }
  in.hist = 1e-9;  // sticking: the spring advances by δ̇_t δt
  const law::ContactForce f = law::contactLaw<false, true, false, law::PairArithmetic>(in, c);
  EXPECT_FALSE(f.slide);
  const double vt = -in.dvx * in.ny + in.dvy * in.nx - (in.ri * in.wi + in.rj * in.wj);
  EXPECT_NEAR(f.hist, in.hist + vt * c.dt, 1e-18);
  EXPECT_NEAR(f.ft, -c.kt * f.hist, 1e-12);
}

TEST(OneLaw, ArithmeticChoicesDifferInTheLastBitsOnly) {
  const ContactCoefficients c = lawCoefficients();
  std::uint64_t seed = 12345;
  const auto uniform = [&seed](double lo, double hi) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 1000; ++k) {
    law::ContactInput in;
    const double a = uniform(0, 2 * M_PI);
    in.overlap = uniform(0, 1e-4);
    in.nx = std::cos(a);
    in.ny = std::sin(a);
    in.dvx = uniform(-0.1, 0.1);
    in.dvy = uniform(-0.1, 0.1);
    in.ri = uniform(1e-3, 2e-3);
    in.wi = uniform(-10, 10);
    in.sqrt_meff = uniform(0.01, 0.1);
    in.mu = 0.4;
    in.hist = uniform(-1e-5, 1e-5);
    const law::ContactForce p = law::contactLaw<true, true, false, law::PairArithmetic>(in, c);
    const law::ContactForce b = law::contactLaw<true, true, false, law::BodyArithmetic>(in, c);
    const law::ContactForce r = law::reportLaw(true, true, true, in, c);
    const double tol = 1e-12 * (1 + std::fabs(p.fn));
    EXPECT_NEAR(p.fn, b.fn, tol);
    EXPECT_NEAR(p.ft, b.ft, tol);
    EXPECT_NEAR(p.hist, b.hist, 1e-12 * (1e-6 + std::fabs(p.hist)));
    EXPECT_NEAR(r.elastic + r.damping, p.fn, tol);
    EXPECT_NEAR(r.ft, p.ft, tol);
  }
}

TEST(OneLaw, ReportBetweenPassesReadsTheSpring) {
  const ContactCoefficients c = lawCoefficients();
  const law::ContactInput in = approaching();
  const law::ContactForce r = law::reportLaw(false, true, true, in, c);
  EXPECT_EQ(r.elastic, c.kn * in.overlap);
  EXPECT_EQ(r.damping, 0.0);
  EXPECT_EQ(r.ft, -c.kt * in.hist);
  EXPECT_FALSE(r.slide);
}

}  // namespace
}  // namespace rhizodem

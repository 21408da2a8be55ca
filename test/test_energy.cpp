// The soil's energy budget (diagnostics.energy, energy_ledger.h) against
// answers known without it: a damped collision loses to damping exactly the
// kinetic energy the disks lose, a sliding block loses its kinetic energy to
// friction (μ m g per metre slid), elastic disks store what they had, and a
// root growing into the small sample puts in what the soil stores and
// dissipates, with a residual that falls with δt. Keeping the budget does
// not change a single bit of the run.
#include <gtest/gtest.h>

#include <cmath>

#include "root_fixture.h"

namespace rhizodem {
namespace {

using test::disks;
using test::effects;
using test::sceneWith;

constexpr double kBox = 1.0;

Scene withLedger(Scene s) {
  s.diagnostics.energy = 1;
  return s;
}

// Two disks approaching head on at 0.1 m/s each, no gravity; run until apart.
struct Collision {
  double e0, kinetic_end, damping, residual;
};

Collision headOn(double safety) {
  Scene s = withLedger(sceneWith(effects({Effect::Damping})));
  s.time.safety = safety;
  const double r = 1e-3;
  Particles p = disks({{0.5 - r - 1e-5, 0.5, r}, {0.5 + r + 1e-5, 0.5, r}});
  p.v(0, 0) = 0.1;
  p.v(0, 1) = -0.1;
  Simulation sim(s, p, kBox);
  const double e0 = 0.5 * (p.mass[0] + p.mass[1]) * 0.01;
  sim.run(static_cast<std::int64_t>(2e-3 / sim.dt()));
  const EnergyLedger& l = *sim.energyLedger();
  EXPECT_LT(sim.particles().v(0, 0), 0.0) << "the disks bounced apart";
  return {e0, l.now().kinetic, l.damping(), l.residual()};
}

// The damping force acts with the half-step velocity (kick-drift-kick), so a
// collision of ~16 steps dissipates a few per cent more than the exact
// dynamics would: the budget shows that error, and it falls as δt (measured:
// residual -4.8 % of E0 at the default step, -2.2 % at δt/2, -1.1 % at δt/4).
TEST(EnergyLedger, DampingTakesWhatTheCollisionLoses) {
  const Collision c = headOn(0.1), fine = headOn(0.05), finer = headOn(0.025);
  const double lost = c.e0 - c.kinetic_end;
  EXPECT_GT(lost / c.e0, 0.05) << "the collision is inelastic";
  EXPECT_NEAR(c.damping / lost, 1.0, 0.12) << "the damping tally is the kinetic energy lost";
  EXPECT_NEAR(finer.damping / (finer.e0 - finer.kinetic_end), 1.0, 0.03) << "closer at δt/4";
  EXPECT_LT(std::fabs(c.residual) / c.e0, 0.06);
  EXPECT_GT(c.residual / fine.residual, 1.8) << "first order: halving δt halves the residual";
  EXPECT_GT(fine.residual / finer.residual, 1.8);
  std::printf("head-on: lost %.4g of E0, damping / lost %.6f, residual / E0 %.3g (%.3g at dt/2)\n",
              lost / c.e0, c.damping / lost, c.residual / c.e0, fine.residual / fine.e0);
  std::printf("head-on at dt/4: residual / E0 %.3g\n", finer.residual / finer.e0);
}

TEST(EnergyLedger, FrictionTakesTheKineticEnergyOfASlidingBlock) {
  Scene s = withLedger(sceneWith(effects({Effect::Damping, Effect::Friction, Effect::Gravity})));
  const double r = 1.5e-3, mu = s.contact.mu_wall;
  Particles p = disks({{0.5, r - 2e-7, r}});
  p.inv_inertia[0] = 0.0;  // a block: it slides, it does not roll
  Simulation sim(s, p, kBox);
  sim.run(static_cast<std::int64_t>(0.02 / sim.dt()));  // settle on the floor
  const double v0 = 0.05, x0 = sim.particles().x(0, 0);
  sim.edit([&](Particles& q, Root*) { q.v(0, 0) = v0; });
  const EnergyLedger before = *sim.energyLedger();
  sim.run(static_cast<std::int64_t>(0.03 / sim.dt()));
  const EnergyLedger& l = *sim.energyLedger();
  ASSERT_LT(std::fabs(sim.particles().v(0, 0)), 1e-4) << "the block stopped";
  const double m = p.mass[0], slid = sim.particles().x(0, 0) - x0;
  const double friction = l.tangential() - before.tangential();
  EXPECT_NEAR(friction / (0.5 * m * v0 * v0), 1.0, 0.02) << "friction took its kinetic energy";
  EXPECT_NEAR(friction / (mu * m * 9.81 * slid), 1.0, 0.02) << "μ m g per metre slid";
  // Setting v by hand put ½ m v0² in without work: the residual grew by it.
  const double made = 0.5 * m * v0 * v0;
  EXPECT_LT(std::fabs(l.residual() - before.residual() - made) / made, 0.01);
}

TEST(EnergyLedger, ElasticDisksKeepWhatTheyHad) {
  Scene s = withLedger(sceneWith(effects({Effect::Gravity})));
  s.time.safety = 0.1;  // the 0.5 % bound below is for this δt (the residual grows as δt²)
  Particles p = disks({{0.3, 0.012, 1.5e-3}, {0.3015, 0.020, 1.2e-3}, {0.31, 0.004, 1.8e-3}});
  Simulation sim(s, p, 0.4);
  sim.run(static_cast<std::int64_t>(0.3 / sim.dt()));
  const EnergyLedger& l = *sim.energyLedger();
  EXPECT_NEAR(l.now().kinetic, sim.diagnostics().kinetic_energy, 1e-15)
      << "the ledger's kinetic energy is the diagnostics'";
  EXPECT_EQ(l.damping(), 0.0);
  EXPECT_EQ(l.tangential(), 0.0);
  const double scale = std::fabs(l.initial() - l.now().normal_spring) + l.now().kinetic;
  EXPECT_LT(std::fabs(l.residual()) / scale, 5e-3) << "stored energy is kept";
}

// A root grows into the small settled sample for `steps` steps.
struct Budget {
  double root_work, residual, stored, dissipated;
  std::uint64_t hash;
  std::vector<double> cap;
};

Budget grow(double dt, int respa, bool ledger, int steps) {
  static const Simulation sample = test::smallSample();
  RootOptions o;
  o.growth_rate = 0.2;  // crosses the gap and loads the cap within the window
  Simulation sim = sample;
  Scene run;
  run.kind = SceneKind::Grow;
  run.effects = sample.scene().effects.with(Effect::Root);
  run.root = o;
  run.time.dt = dt;
  run.time.root_respa = respa;
  run.diagnostics.energy = ledger ? 1 : 0;
  sim.adoptRunScene(run);
  addRoot(sim, false);
  Budget b{};
  for (int k = 0; k < steps; ++k) {
    stepWithRules(sim);
    b.cap.push_back(sim.capForce().axial);
  }
  b.hash = test::stateHash(sim.particles());
  if (const EnergyLedger* l = sim.energyLedger()) {
    b.root_work = l->rootWork();
    b.residual = l->residual();
    b.stored = l->now().stored() - l->initial();
    b.dissipated = l->damping() + l->tangential();
  }
  return b;
}

TEST(EnergyLedger, RootGrowthInSoilBalancesAndTheResidualFallsWithTheStep) {
  const double dt = 0.1 * test::smallSample().stableStep().bound;
  for (int respa : {1, 0}) {
    const int steps = 3000;
    const Budget b = grow(dt, respa, true, steps), half = grow(dt / 2, respa, true, 2 * steps);
    const Budget off = grow(dt, respa, false, steps);
    EXPECT_EQ(b.hash, off.hash) << "keeping the budget changes nothing (root_respa " << respa << ")";
    EXPECT_EQ(b.cap, off.cap);
    ASSERT_GT(b.root_work, 0.0) << "the root pushed the soil";
    EXPECT_GT(b.dissipated, 0.0);
    EXPECT_LT(std::fabs(b.residual) / b.root_work, 0.05);
    EXPECT_LT(std::fabs(half.residual), std::fabs(b.residual)) << "root_respa " << respa;
    std::printf("root_respa %d: root work %.4g J/m = stored %.4g + dissipated %.4g + residual %.3g "
                "(%.3g of the work; %.3g at dt/2)\n",
                respa, b.root_work, b.stored, b.dissipated, b.residual, b.residual / b.root_work,
                half.residual / half.root_work);
  }
}

}  // namespace
}  // namespace rhizodem

// The stable time step and the diagnosis of an unstable run.
#include <gtest/gtest.h>

#include <cmath>

#include "rhizodem/core/errors.h"
#include "test_util.h"

namespace rhizodem {
namespace {

using test::disks;
using test::effects;

TEST(TimeStep, BoundFollowsTheStiffestModeOfTheLightestDisk) {
  const double m = 0.01, k = 1e6;
  const StableStep plain = stableStep(m, k, k, 0.3, false, false);
  EXPECT_NEAR(plain.bound, 2.0 / std::sqrt(2 * k / m), 1e-15);
  const StableStep fric = stableStep(m, k, k, 0.3, false, true);
  EXPECT_NEAR(fric.bound, 2.0 / std::sqrt(6 * k / m), 1e-15);
  EXPECT_NE(fric.limited_by.find("tangential"), std::string::npos);
  const StableStep damped = stableStep(m, k, k, 0.3, true, true);
  EXPECT_NEAR(damped.bound, fric.bound * (std::sqrt(1.09) - 0.3), 1e-15);
}

TEST(TimeStep, DefaultIsTheSafetyFractionOfTheBound) {
  Scene s;
  Particles p = disks({{0.5, 0.5, 1e-3}, {0.6, 0.5, 2e-3}});
  Simulation sim(s, p, 1.0);
  EXPECT_DOUBLE_EQ(sim.dt(), s.time.safety * sim.stableStep().bound);
  EXPECT_NEAR(sim.stableStep().bound,
              stableStep(p.minMass(), 1e6, 1e6, 0.3, true, true).bound, 0.0);
}

TEST(TimeStep, AUserStepAboveTheBoundIsRefusedNamingBothNumbers) {
  Scene s;
  Particles p = disks({{0.5, 0.5, 1e-3}});
  const double bound = stableStep(p.minMass(), 1e6, 1e6, 0.3, true, true).bound;
  s.time.dt = 1.5 * bound;
  try {
    Simulation sim(s, p, 1.0);
    FAIL() << "accepted dt above the bound";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("time.dt"), std::string::npos) << msg;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", 1.5 * bound);
    EXPECT_NE(msg.find(buf), std::string::npos) << msg;
    std::snprintf(buf, sizeof buf, "%g", bound);
    EXPECT_NE(msg.find(buf), std::string::npos) << msg;
  }
  s.time.dt = 0.99 * bound;
  EXPECT_THROW(Simulation(s, p, 1.0), ConfigError) << "above the safe fraction of the bound";
  s.time.dt = kSafeStepFraction * bound;
  EXPECT_NO_THROW(Simulation(s, p, 1.0));
}

TEST(TimeStep, TheRefusalNamesTheLimitAndTheLargestAllowedAndUnsafeLiftsIt) {
  Scene s;
  Particles p = disks({{0.5, 0.5, 1e-3}});
  const double bound = stableStep(p.minMass(), 1e6, 1e6, 0.3, true, true).bound;
  s.time.dt = 0.8 * bound;
  try {
    Simulation sim(s, p, 1.0);
    FAIL() << "accepted dt above the safe fraction";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    char buf[64];
    std::snprintf(buf, sizeof buf, "largest allowed is time.dt = %g s", kSafeStepFraction * bound);
    EXPECT_NE(msg.find(buf), std::string::npos) << msg;
    EXPECT_NE(msg.find("tangential contact spring K_t"), std::string::npos) << msg;
    EXPECT_NE(msg.find("time.unsafe: 1"), std::string::npos) << msg;
  }
  s.time.unsafe = 1;
  Simulation sim(s, p, 1.0);
  EXPECT_EQ(sim.dt(), 0.8 * bound);
}

TEST(TimeStep, AnUnstableRunStopsWithADiagnosisInsteadOfNaNs) {
  // Make one disk 1e6 times lighter behind the step's back: the contact
  // oscillation at the chosen δt blows up, and the run must stop and say so.
  Scene s;
  s.effects = effects({Effect::Friction});
  Particles p = disks({{0.5, 0.5, 1.5e-3}, {0.5 + 3e-3 - 1e-5, 0.5, 1.5e-3}});
  Simulation sim(s, p, 1.0);
  sim.edit([](Particles& q, Root*) {
    q.inv_mass[1] *= 1e6;
    q.inv_inertia[1] *= 1e6;
  });
  try {
    sim.run(100000);
    FAIL() << "the unstable run did not stop";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unstable run"), std::string::npos) << msg;
    EXPECT_NE(msg.find("step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle"), std::string::npos) << msg;
  }
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    EXPECT_TRUE(std::isfinite(sim.particles().x(0, i))) << "stopped before the state went non-finite";
}

TEST(TimeStep, ANonFinitePositionIsNamed) {
  Scene s;
  Particles p = disks({{0.5, 0.5, 1e-3}, {0.7, 0.5, 1e-3}});
  Simulation sim(s, p, 1.0);
  sim.edit([](Particles& q, Root*) { q.v(1, 1) = std::nan(""); });
  try {
    sim.run(10);
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite position of particle 1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rhizodem

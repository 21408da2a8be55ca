// Degenerate root options are refused when the root is planted, with the
// key, the value and the bound they break (growth_limits.h).
#include <gtest/gtest.h>

#include <cstdio>

#include "hard_case_report.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth_limits.h"
#include "rhizodem/io/sample_file.h"
#include "rhizodem/io/scene_yaml.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The ConfigError of planting `scene`'s root in empty space ("" if none).
std::string plantingError(const Scene& scene, bool rigid = false) {
  Simulation sim(scene, test::parkedDisk(), 1.0);
  try {
    addRoot(sim, rigid, Eigen::Vector2d(0.5, 0.5));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// δt and u_g of a root planted with the scene (ℓ_g and max_depth do not change them).
double growthPerStep(const Scene& scene) {
  Simulation sim(scene, test::parkedDisk(), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  return sim.root().growthRate() * sim.dt();
}

void expectHas(const std::string& msg, std::initializer_list<std::string> parts) {
  ASSERT_FALSE(msg.empty()) << "accepted";
  for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " in: " << msg;
}

TEST(GrowthLimits, TheDefaultRootIsAccepted) {
  EXPECT_EQ(plantingError(test::rootScene()), "");
}

TEST(GrowthLimits, AnElementLengthOf1e9IsRefusedAsANewUserWouldMeetIt) {
  // grow_default.yaml --set root.element_length=1e-9 in the bundled sample.
  const std::string dir = RHIZODEM_SOURCE_DIR;
  const Scene run =
      loadScene(dir + "/config/grow_default.yaml", {{"root.element_length", 1e-9}});
  Simulation sim = loadSample(dir + "/config/samples/reference.sample");
  sim.adoptRunScene(run);
  try {
    addRoot(sim, false);
    FAIL() << "accepted root.element_length = 1e-9";
  } catch (const ConfigError& e) {
    const double per_step = sim.root().growthRate() * sim.dt();
    expectHas(e.what(), {"root.element_length = 1e-09 m", "less than 100 growth steps",
                         "root.element_length >= " + num(100 * per_step) + " m"});
    test::reportHardCase("element_length_1e-9", "refused", 1e-9 / (100 * per_step),
                         "root.element_length / its lower bound (refused below 1)",
                         sim.particles().size(), 0);
  }
}

TEST(GrowthLimits, AnElementOfFewerThan100StepsIsRefused) {
  Scene s = test::rootScene();
  const double per_step = growthPerStep(s);
  s.root.element_length = 99 * per_step;
  expectHas(plantingError(s), {"root.element_length = " + num(s.root.element_length),
                               "root.element_length >= " + num(100 * per_step)});
  s.root.element_length = 101 * per_step;
  EXPECT_EQ(plantingError(s), "");
}

TEST(GrowthLimits, AGivenStepAtWhichTheTipAdvancesMoreThanAHundredthOfTheRadiusIsRefused) {
  Simulation probe(test::rootScene(), test::parkedDisk(), 1.0);
  addRoot(probe, false, Eigen::Vector2d(0.5, 0.5));
  Scene s = test::rootScene(1.0, 10.0);
  s.root.element_length = 0.1;   // long enough for the element check
  s.time.dt = probe.dt();         // the automatic step of the default rate, given
  const double dt = probe.dt(), largest = 0.01 * 0.5e-3;  // min(R_min, R_r) = R_r
  expectHas(plantingError(s), {"u_g = 10 m/s", "0.01 min(R_min, R_r) = " + num(largest) + " m",
                               "u_g <= " + num(largest / dt) + " m/s"});
  test::reportHardCase("growth_rate_10_m_per_s_given_dt", "refused", 10.0 / (largest / dt),
                       "u_g / its upper bound at the given time.dt (refused above 1)", 1, 0);
}

TEST(GrowthLimits, AnAutomaticStepIsCappedWhereTheTipWouldOutrunItsContacts) {
  Simulation probe(test::rootScene(), test::parkedDisk(), 1.0);
  addRoot(probe, false, Eigen::Vector2d(0.5, 0.5));
  ASSERT_FALSE(probe.stepPolicy().growth_capped) << "the default rate is far from the cap";
  Scene s = test::rootScene(1.0, 10.0);
  s.root.element_length = 0.1;
  s.root.max_depth = 2e-3;
  Simulation sim(s, test::parkedDisk(), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  const double largest = 0.01 * 0.5e-3, per_step = 10.0 * sim.dt();
  EXPECT_TRUE(sim.stepPolicy().growth_capped);
  EXPECT_LE(per_step, largest);
  EXPECT_GT(per_step, largest * (1 - 1e-12)) << "capped at the limit, not below it";
  EXPECT_LT(sim.dt(), probe.dt()) << "smaller than time.safety x the bound";
  EXPECT_EQ(sim.dt(), sim.stepPolicy().growth_limit);
  EXPECT_NE(sim.stepPolicy().describe().find("capped by the root's growth"), std::string::npos)
      << sim.stepPolicy().describe();
  EXPECT_NE(sim.stepPolicy().yaml().find("dt_growth_capped: 1"), std::string::npos);
  EXPECT_NE(probe.stepPolicy().yaml().find("dt_growth_capped: 0"), std::string::npos);
  std::int64_t steps = 0;
  for (; steps < 2000 && sim.capForce().depth < 2e-3; ++steps) stepWithRules(sim);
  EXPECT_GE(sim.capForce().depth, 2e-3 - largest) << "2 mm at 0.01 R_r per step, a few hundred steps";
  EXPECT_TRUE(sim.root().tip().allFinite());
  test::reportHardCase("growth_rate_10_m_per_s", "stable", per_step / largest,
                       "u_g δt / 0.01 min(R_min, R_r) at the automatic (capped) δt", 1, steps);
}

TEST(GrowthLimits, AMaxDepthShorterThanOneElementIsAllowed) {
  Scene s = test::rootScene();
  s.root.max_depth = 5e-4;  // a short run, as the sweeps' timing runs
  EXPECT_EQ(plantingError(s), "");
}

TEST(GrowthLimits, ARecordIntervalLongerThanTheRunIsRefused) {
  Scene s = test::rootScene();
  s.root.max_time = 1e-3;
  const double dt = [&] {
    Simulation sim(s, test::parkedDisk(), 1.0);
    addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
    return sim.dt();
  }();
  const double steps = std::floor(1e-3 / dt);
  s.root.record_interval = static_cast<int>(steps) + 1;
  expectHas(plantingError(s), {"root.record_interval = " + std::to_string(s.root.record_interval),
                               "longer than the whole run",
                               "root.record_interval <= " + num(steps)});
  test::reportHardCase("record_interval_past_the_run", "refused", s.root.record_interval / steps,
                       "root.record_interval / the run's steps (refused above 1)", 1, 0);
  s.root.record_interval = static_cast<int>(steps);
  EXPECT_EQ(plantingError(s), "");
}

TEST(GrowthLimits, TheTimeLimitIsMaxTimeOrThreeMaxDepthsOfGrowth) {
  RootOptions o;
  EXPECT_DOUBLE_EQ(growthTimeLimit(o, 0.01), 3 * 0.03 / 0.01);
  o.max_time = 2;
  EXPECT_EQ(growthTimeLimit(o, 0.01), 2);
}

}  // namespace
}  // namespace rhizodem

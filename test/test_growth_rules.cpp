// The growth rules apart from the mechanics: what they answer, and that a
// run asking an outside controller (as the ROS graph does) is the same run.
#include <gtest/gtest.h>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth_rules.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

TEST(GrowthRules, StartGivesTheGrowthRateAndKbOnTheOneJoint) {
  RootOptions o = test::rootScene(2.0, 0.0).root;
  o.tau_over_tg = 50;
  GrowthRequest r;
  r.kind = GrowthRequest::Kind::Start;
  r.step = 7;
  r.angle = {-1.5, -1.5};
  r.mean_diameter = 3e-3;
  r.relaxation_time = 0.02;
  const GrowthCommand c = GrowthRules(o).decide(r);
  EXPECT_EQ(c.step, 7);
  EXPECT_DOUBLE_EQ(c.growth_rate, 3e-3 / (50 * 0.02));
  ASSERT_EQ(c.stiffness.size(), 2u);
  EXPECT_EQ(c.stiffness[1], 2.0);
  EXPECT_EQ(c.rest[1], 0.0);
  o.growth_rate = 0.01;
  EXPECT_EQ(GrowthRules(o).decide(r).growth_rate, 0.01);
}

TEST(GrowthRules, MatureRemodelsEveryJointAndGivesTheNewMeristemKb) {
  RootOptions o = test::rootScene(1.0, 0.05).root;
  o.kb_ratio = 100;
  GrowthRequest r;
  r.kind = GrowthRequest::Kind::Mature;
  r.angle = {-1.5, -1.4, -1.1};  // seed, one mature element, the meristem at ℓ_g
  const GrowthCommand c = GrowthRules(o).decide(r);
  ASSERT_EQ(c.rest.size(), 4u);
  EXPECT_DOUBLE_EQ(c.rest[1], -1.5 - -1.4);
  EXPECT_DOUBLE_EQ(c.rest[2], -1.4 - -1.1);
  EXPECT_EQ(c.rest[3], 0.0);
  EXPECT_EQ(c.stiffness[1], 100.0);
  EXPECT_EQ(c.stiffness[2], 100.0);
  EXPECT_EQ(c.stiffness[3], 1.0);
}

// A root growing round a fixed disk (so it bends and remodels).
Simulation bentRootRun() {
  Scene s = test::rootScene(0.05, 0.05);
  Particles p = test::disksAt({{0.5012, 0.496, 2e-3}}, true);
  return Simulation(s, p, 1.0);
}

TEST(GrowthController, AnOutsideControllerWithTheSameRulesGivesTheSameRun) {
  Simulation a = bentRootRun(), b = bentRootRun();
  int asked = 0;
  const GrowthRules rules(b.scene().root);
  b.setGrowthController([&](const GrowthRequest& r) {
    ++asked;
    return rules.decide(r);
  });
  a.addRoot(false, Eigen::Vector2d(0.5, 0.5));
  b.addRoot(false, Eigen::Vector2d(0.5, 0.5));
  for (int k = 0; k < 60000; ++k) {
    a.step();
    b.step();
  }
  ASSERT_GT(a.root().elements(), 3);
  EXPECT_EQ(asked, a.root().elements()) << "one Start, then one request per new element";
  ASSERT_EQ(a.root().bodies.size(), b.root().bodies.size());
  for (std::size_t k = 0; k < a.root().bodies.size(); ++k) {
    EXPECT_EQ(a.root().bodies[k].alpha, b.root().bodies[k].alpha);
    EXPECT_EQ(a.root().rest[k], b.root().rest[k]);
  }
  EXPECT_EQ(a.capForce().axial, b.capForce().axial);
}

TEST(GrowthController, ACommandStifferThanTheTimeStepWasChosenForIsRefused) {
  Simulation sim = bentRootRun();
  const GrowthRules rules(sim.scene().root);
  sim.setGrowthController([&](const GrowthRequest& r) {
    GrowthCommand c = rules.decide(r);
    c.stiffness.back() *= 10;
    return c;
  });
  try {
    sim.addRoot(false, Eigen::Vector2d(0.5, 0.5));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("root.kb"), std::string::npos) << e.what();
  }
}

TEST(GrowthController, AnAnswerToAnotherStepOrWithTheWrongJointCountIsRefused) {
  Simulation sim = bentRootRun();
  const GrowthRules rules(sim.scene().root);
  sim.setGrowthController([&](const GrowthRequest& r) {
    GrowthCommand c = rules.decide(r);
    c.step += 1;
    return c;
  });
  EXPECT_THROW(sim.addRoot(false, Eigen::Vector2d(0.5, 0.5)), ConfigError);
  Simulation sim2 = bentRootRun();
  sim2.setGrowthController([&](const GrowthRequest& r) {
    GrowthCommand c = rules.decide(r);
    if (r.kind == GrowthRequest::Kind::Mature) c.rest.pop_back();
    return c;
  });
  sim2.addRoot(false, Eigen::Vector2d(0.5, 0.5));
  EXPECT_THROW(
      {
        for (int k = 0; k < 60000; ++k) sim2.step();
      },
      ConfigError);
}

TEST(RootObserver, CapRecordsCarryTheStepAndTimeOfTheStateTheyMeasure) {
  Simulation sim = bentRootRun();
  sim.addRoot(false, Eigen::Vector2d(0.5, 0.5));
  int records = 0;
  RootObserver obs;
  obs.on_cap = [&](const CapForce& c) {
    ++records;
    EXPECT_EQ(c.step, sim.stepCount());
    EXPECT_EQ(c.step % sim.scene().root.record_interval, 0);
    EXPECT_EQ(c.time, sim.time());
  };
  sim.setRootObserver(obs);
  for (int k = 0; k < 100; ++k) sim.step();
  EXPECT_EQ(records, 100 / sim.scene().root.record_interval);
}

}  // namespace
}  // namespace rhizodem

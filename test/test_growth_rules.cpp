// The growth rules apart from the mechanics: what they answer, and that a
// driver answering the stepper's requests itself (as the ROS graph does) gives the same run.
#include <gtest/gtest.h>

#include <stdexcept>

#include "rhizodem/core/growth.h"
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

TEST(GrowthDriver, AnOutsideDriverWithTheSameRulesGivesTheSameRun) {
  Simulation a = bentRootRun(), b = bentRootRun();
  int asked = 0;
  const GrowthRules rules(b.scene().root);
  addRoot(a, false, Eigen::Vector2d(0.5, 0.5));
  b.answerGrowth(rules.decide(b.plantRoot(false, Eigen::Vector2d(0.5, 0.5))));
  ++asked;
  for (int k = 0; k < 60000; ++k) {
    stepWithRules(a);
    StepEvents e = b.step();
    if (e.growth) {
      ++asked;
      EXPECT_FALSE(e.stepped) << "no step is taken before the rules answer";
      e = b.answerGrowth(rules.decide(*e.growth));
      EXPECT_TRUE(e.new_element);
    }
    EXPECT_TRUE(e.stepped);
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

TEST(GrowthDriver, AMaturationIsAskedBetweenTwoWholeSteps) {
  Simulation sim = bentRootRun();
  const GrowthRequest start = sim.plantRoot(false, Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(start.kind, GrowthRequest::Kind::Start);
  EXPECT_THROW(sim.step(), std::logic_error);
  EXPECT_THROW(sim.state(), std::logic_error) << "planting is not answered";
  sim.answerGrowth(GrowthRules(sim.scene().root).decide(start));
  EXPECT_THROW(sim.answerGrowth(GrowthRules(sim.scene().root).decide(start)), std::logic_error)
      << "no request is open";
  StepEvents e;
  while (!e.growth) e = sim.step();
  EXPECT_EQ(e.growth->kind, GrowthRequest::Kind::Mature);
  EXPECT_FALSE(e.stepped);
  const std::int64_t at = sim.stepCount();
  EXPECT_EQ(e.growth->step, at) << "asked after step `at`, before the next one";
  EXPECT_GE(sim.root().meristem().length, sim.scene().root.element_length);
  ASSERT_TRUE(sim.openGrowthRequest());
  const StepEvents again = sim.step();
  ASSERT_TRUE(again.growth) << "the same request until it is answered";
  EXPECT_EQ(again.growth->step, at);
  EXPECT_EQ(sim.stepCount(), at);
  const int elements = sim.root().elements();
  e = sim.answerGrowth(GrowthRules(sim.scene().root).decide(*e.growth));
  EXPECT_TRUE(e.stepped);
  EXPECT_TRUE(e.new_element);
  EXPECT_EQ(sim.stepCount(), at + 1);
  EXPECT_EQ(sim.root().elements(), elements + 1);
  EXPECT_NEAR(sim.root().bodies[elements].length, sim.scene().root.element_length, 1e-15);
  EXPECT_LT(sim.root().meristem().length, sim.scene().root.element_length);
  EXPECT_FALSE(sim.openGrowthRequest());
}

// The root's bodies, the cap force and the disks of two runs, bit for bit.
void expectSameRun(const World& a, const World& b) {
  ASSERT_EQ(a.step, b.step);
  ASSERT_EQ(a.root->bodies.size(), b.root->bodies.size());
  for (std::size_t k = 0; k < a.root->bodies.size(); ++k) {
    EXPECT_EQ(a.root->bodies[k].alpha, b.root->bodies[k].alpha) << "body " << k;
    EXPECT_EQ(a.root->bodies[k].c, b.root->bodies[k].c) << "body " << k;
    EXPECT_EQ(a.root->rest[k], b.root->rest[k]) << "joint " << k;
  }
  EXPECT_EQ(a.cap.axial, b.cap.axial);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.v, b.particles.v);
}

TEST(GrowthDriver, TheStepperAdvancesAWorldItIsGiven) {
  Simulation sim = bentRootRun();
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  const GrowthRules rules(sim.scene().root);
  World other = sim.world();
  int matured = 0;
  for (int k = 0; k < 30000; ++k) {
    StepEvents e = sim.step(other);
    if (e.growth) e = sim.answerGrowth(other, rules.decide(*e.growth));
    matured += e.new_element;
  }
  ASSERT_GE(matured, 2);
  EXPECT_EQ(sim.stepCount(), 0) << "stepping another World leaves the own one alone";
  EXPECT_EQ(sim.root().elements(), 1);
  for (int k = 0; k < 30000; ++k) stepWithRules(sim);
  expectSameRun(sim.world(), other);

  Simulation soil_only(sim.scene(), test::disksAt({{0.5012, 0.496, 2e-3}}, true), 1.0);
  World rootless = soil_only.world();
  EXPECT_THROW(sim.step(rootless), std::invalid_argument);
}

TEST(GrowthDriver, AStateTakenWhileAMaturationIsDueResumesTheSameRun) {
  Simulation a = bentRootRun(), b = bentRootRun();
  addRoot(a, false, Eigen::Vector2d(0.5, 0.5));
  addRoot(b, false, Eigen::Vector2d(0.5, 0.5));
  while (!a.step().growth) {
  }
  const Simulation::State s = a.state();
  b.restoreState(s, "state");
  ASSERT_TRUE(b.openGrowthRequest()) << "the restored run asks again";
  EXPECT_EQ(b.openGrowthRequest()->step, a.stepCount());
  for (int k = 0; k < 20000; ++k) {
    stepWithRules(a);
    stepWithRules(b);
  }
  expectSameRun(a.world(), b.world());
}

TEST(GrowthDriver, CheckRootThrowsWhatPlantingWouldAndChangesNothing) {
  Simulation sim = bentRootRun();
  EXPECT_NO_THROW(sim.checkRoot(false, Eigen::Vector2d(0.5, 0.5)));
  EXPECT_FALSE(sim.hasRoot());
  Scene s = sim.scene();
  s.root.gap_ratio = 0.01;  // d_gap/2 above the smallest radius
  Simulation bad(s, sim.particles(), 1.0);
  EXPECT_THROW(bad.checkRoot(false, Eigen::Vector2d(0.5, 0.5)), ConfigError);
  EXPECT_THROW(addRoot(bad, false, Eigen::Vector2d(0.5, 0.5)), ConfigError);
}

TEST(GrowthDriver, ACommandStifferThanTheTimeStepWasChosenForIsRefused) {
  Simulation sim = bentRootRun();
  const GrowthRules rules(sim.scene().root);
  GrowthCommand c = rules.decide(sim.plantRoot(false, Eigen::Vector2d(0.5, 0.5)));
  c.stiffness.back() *= 10;
  try {
    sim.answerGrowth(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("root.kb"), std::string::npos) << e.what();
  }
}

TEST(GrowthDriver, AnAnswerToAnotherStepOrWithTheWrongJointCountIsRefused) {
  Simulation sim = bentRootRun();
  const GrowthRules rules(sim.scene().root);
  GrowthCommand c = rules.decide(sim.plantRoot(false, Eigen::Vector2d(0.5, 0.5)));
  c.step += 1;
  EXPECT_THROW(sim.answerGrowth(c), ConfigError);
  Simulation sim2 = bentRootRun();
  addRoot(sim2, false, Eigen::Vector2d(0.5, 0.5));
  EXPECT_THROW(
      {
        for (int k = 0; k < 60000; ++k) {
          const StepEvents e = sim2.step();
          if (!e.growth) continue;
          GrowthCommand m = rules.decide(*e.growth);
          m.rest.pop_back();
          sim2.answerGrowth(m);
        }
      },
      ConfigError);
}

TEST(StepEvents, CapRecordsCarryTheStepAndTimeOfTheStateTheyMeasure) {
  Simulation sim = bentRootRun();
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  int records = 0;
  for (int k = 0; k < 100; ++k) {
    if (!stepWithRules(sim).record_due) continue;
    ++records;
    const CapForce& c = sim.capForce();
    EXPECT_EQ(c.step, sim.stepCount());
    EXPECT_EQ(c.step % sim.scene().root.record_interval, 0);
    EXPECT_EQ(c.time, sim.time());
  }
  EXPECT_EQ(records, 100 / sim.scene().root.record_interval);
}

}  // namespace
}  // namespace rhizodem

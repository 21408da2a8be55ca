// Root mechanics: growth, joints, remodeling, a cantilevered chain.
#include <gtest/gtest.h>

#include <cmath>

#include "rhizodem/core/growth.h"
#include "rhizodem/core/errors.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

using test::kDown;
using test::RootDriver;

TEST(RootGrowth, InEmptySpaceTheTipAdvancesAtUgAndTheRootStaysStraight) {
  Scene s = test::rootScene(1.0, 0.05);
  Simulation sim(s, test::parkedDisk(), 1.0);
  const Eigen::Vector2d seed(0.5, 0.5);
  addRoot(sim, false, seed);
  const double u_g = sim.root().growthRate(), lg = s.root.element_length;
  EXPECT_DOUBLE_EQ(u_g, 0.05);
  const std::int64_t steps = static_cast<std::int64_t>(0.2 / sim.dt());
  for (std::int64_t k = 0; k < steps; ++k) {
    stepWithRules(sim);
    ASSERT_EQ(sim.capForce().axial, 0.0) << "no soil, no force";
  }
  const Root& r = sim.root();
  const double grown = u_g * sim.time();
  EXPECT_NEAR(seed.y() - r.tip().y(), grown, 1e-12);
  EXPECT_NEAR(r.tip().x(), seed.x(), 1e-15);
  EXPECT_EQ(r.elements(), static_cast<int>(std::floor(grown / lg)) + 1);
  for (std::size_t b = 1; b + 1 < r.bodies.size(); ++b) {
    EXPECT_NEAR(r.bodies[b].length, lg, 1e-15) << "element " << b;
    EXPECT_NEAR(r.bodies[b].alpha, kDown, 1e-15) << "element " << b;
    EXPECT_NEAR(r.bodies[b].c.x(), seed.x(), 1e-15);
  }
  EXPECT_LT(r.meristem().length, lg);
  const auto shape = r.shape();
  for (std::size_t k = 1; k < shape.size(); ++k)
    EXPECT_NEAR((shape[k] - shape[k - 1]).norm(), k + 1 < shape.size() ? lg : r.meristem().length, 1e-12);
}

// Places the bodies of a root chain-wise from their angles (joints closed).
void layout(Root& r) {
  Eigen::Vector2d p = r.bodies[0].c;
  for (std::size_t b = 1; b < r.bodies.size(); ++b) {
    RootBody& body = r.bodies[b];
    body.c = p + 0.5 * body.length * body.axis();
    p = body.end();
  }
}

TEST(RootJoints, TorsionalSpringGivesKTimesAngleMinusRestAngle) {
  RootOptions o;
  o.kb = 2.0;
  o.kb_ratio = 50.0;
  RootDriver d(o, 0.01);
  d.growStraight(2);  // bodies: seed, 2 mature, meristem
  Root& r = d.root;
  ASSERT_EQ(r.elements(), 3);
  r.bodies[1].alpha = kDown + 0.10;
  r.bodies[2].alpha = kDown + 0.25;
  r.bodies[3].alpha = kDown + 0.45;
  r.rest[1] = 0.02;
  r.rest[2] = -0.05;
  for (RootBody& b : r.bodies) b.v.setZero(), b.w = 0;
  layout(r);
  r.jointForces();
  const double k_old = o.kb * o.kb_ratio, k_cap = o.kb;
  EXPECT_EQ(r.torsionalStiffness(1), k_old);
  EXPECT_EQ(r.torsionalStiffness(3), k_cap);
  const double m1 = k_old * (kDown - r.bodies[1].alpha - r.rest[1]);
  const double m2 = k_old * (r.bodies[1].alpha - r.bodies[2].alpha - r.rest[2]);
  const double m3 = k_cap * (r.bodies[2].alpha - r.bodies[3].alpha - 0.0);
  EXPECT_NEAR(r.bodies[1].t_joint, m1 - m2, 1e-9);
  EXPECT_NEAR(r.bodies[2].t_joint, m2 - m3, 1e-9);
  EXPECT_NEAR(r.bodies[3].t_joint, m3, 1e-9);
  for (std::size_t b = 1; b < 4; ++b) EXPECT_NEAR(r.bodies[b].f_joint.norm(), 0.0, 1e-9);
}

TEST(RootJoints, RemodelingMakesBendsPermanentAndLaterLoadsStillBendElastically) {
  RootOptions o;
  o.kb = 1e-3;
  o.kb_ratio = 1000;
  o.joint_alpha = 1.0;
  RootDriver d(o, 0.01);
  d.growStraight(3);
  // Grow three more elements under a lateral tip load: the soft meristem
  // joint bends, and each new element freezes that bend into the old joints.
  const Eigen::Vector2d side(0.1, 0.0);
  while (d.root.elements() < 7) d.step(side, true);
  Root& r = d.root;
  const double bend = r.bodies[6].alpha - kDown;
  EXPECT_GT(std::fabs(bend), 0.05) << "the load must have bent the root";
  for (std::size_t k = 1; k < r.bodies.size() - 1; ++k)
    EXPECT_NEAR(r.rest[k], r.bodies[k - 1].alpha - r.bodies[k].alpha, 0.02) << "joint " << k;

  // Loads removed: the mature part keeps its shape.
  std::vector<double> loaded;
  for (const RootBody& b : r.bodies) loaded.push_back(b.alpha);
  d.run(0.05, Eigen::Vector2d::Zero(), false);
  for (std::size_t b = 1; b + 1 < r.bodies.size(); ++b)
    EXPECT_NEAR(r.bodies[b].alpha, loaded[b], 0.05 * std::fabs(bend)) << "element " << b;
  std::vector<double> relaxed;
  for (const RootBody& b : r.bodies) relaxed.push_back(b.alpha);

  // A later load bends the old joints elastically, by M / K'_b ...
  const Eigen::Vector2d push(0.0, 0.5);
  d.run(0.05, push, false);
  const Eigen::Vector2d arm = r.tip() - r.bodies[1].start();
  const double moment = arm.x() * push.y() - arm.y() * push.x();
  const double turn1 = (r.bodies[0].alpha - r.bodies[1].alpha) - (kDown - relaxed[1]);
  EXPECT_NEAR(turn1, -moment / (o.kb * o.kb_ratio), 0.1 * std::fabs(moment) / (o.kb * o.kb_ratio));
  // ... and springs back when it is removed.
  d.run(0.05, Eigen::Vector2d::Zero(), false);
  for (std::size_t b = 1; b + 1 < r.bodies.size(); ++b)
    EXPECT_NEAR(r.bodies[b].alpha, relaxed[b], 1e-3) << "element " << b;
}

TEST(RootJoints, CantileveredChainDeflectsAsTheDiscreteChainFormulaSays) {
  // n equal elements, all joints of stiffness K, clamped at the seed, a small
  // perpendicular load P at the tip: joint k turns by P (n − k + 1) ℓ / K, so
  // the tip moves δ = (P ℓ² / K) Σ_{j=1..n} j² (+ n P / K_e of joint shear).
  RootOptions o;
  o.kb = 0.5;
  o.kb_ratio = 1.0;
  o.joint_alpha = 1.0;
  RootDriver d(o, 0.01);
  const int n = 12;
  d.growStraight(n);
  const double lg = o.element_length, P = 1e-3, ke = d.root.elongationalStiffness();
  double sum = 0;
  for (int j = 1; j <= n; ++j) sum += double(j) * j;
  const double expected = P * lg * lg / o.kb * sum + (n + 1) * P / ke;
  const double x0 = d.root.tip().x();
  // Load until static (the joint dashpots damp the slowest mode weakly).
  double deflection = 0, previous = -1;
  for (int k = 0; k < 60 && std::fabs(deflection - previous) > 1e-5 * expected; ++k) {
    previous = deflection;
    d.run(0.1, Eigen::Vector2d(P, 0.0), false);
    deflection = d.root.tip().x() - x0;
  }
  EXPECT_NEAR(deflection, expected, 0.01 * expected) << "tolerance 1 %";
  EXPECT_LT(deflection, 0.05 * n * lg) << "small-deflection regime";
  // The continuous beam (EI = K ℓ) is the n → ∞ limit: P L³ / (3 EI).
  const double beam = P * std::pow(n * lg, 3) / (3 * o.kb * lg);
  EXPECT_NEAR(deflection / beam, 1.0 + 1.5 / n, 0.1);
}

TEST(RootTimeStep, WithRespaTheSoilKeepsItsStepAndTheRootContactsAreSubStepped) {
  Scene s = test::rootScene();
  s.time.root_respa = 1;
  Simulation sim(s, test::parkedDisk(), 1.0);
  const double soil_dt = sim.dt();
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  const StepPolicy& p = sim.stepPolicy();
  EXPECT_TRUE(p.respa);
  EXPECT_EQ(sim.dt(), soil_dt) << "the meristem no longer sets the soil's step";
  ASSERT_LT(p.root_contact.bound, p.soil.bound) << "the scene this test needs";
  const double h = sim.dt() / p.contact_substeps;
  EXPECT_LE(h, s.time.safety * p.root_contact.bound * (1 + 1e-12));
  EXPECT_GT(sim.dt() / (p.contact_substeps - 1), s.time.safety * p.root_contact.bound)
      << "the fewest root-contact sub-steps that do";
  EXPECT_EQ(sim.jointStepBound(), p.joint.bound);
  EXPECT_EQ(sim.rootSubsteps(), p.contact_substeps * p.joint_substeps);
  EXPECT_LE(h / p.joint_substeps, s.time.safety * sim.jointStepBound() * (1 + 1e-12));
  EXPECT_NE(p.describe().find("root-contact sub-steps"), std::string::npos) << p.describe();
  EXPECT_NE(p.yaml().find("root_respa: 1"), std::string::npos);

  // Too few explicit root-contact sub-steps are refused, naming the bound:
  // at δt = 0.5 × the soil's bound this scene needs 3.
  Scene few = s;
  few.time.safety = 0.5;
  few.root.contact_substeps = 2;
  Simulation sim2(few, test::parkedDisk(), 1.0);
  try {
    addRoot(sim2, false, Eigen::Vector2d(0.5, 0.5));
    FAIL() << "accepted a root-contact sub-step above the safe fraction";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("root.contact_substeps = 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("use root.contact_substeps >= 3"), std::string::npos) << e.what();
  }
}

TEST(RootTimeStep, TheStepAccountsForTheRootAndTheJointsAreSubStepped) {
  Scene s = test::rootScene();
  s.time.root_respa = 0;
  Simulation sim(s, test::parkedDisk(), 1.0);
  const double soil_dt = sim.dt();
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  EXPECT_LT(sim.dt(), soil_dt) << "the light meristem's contacts are stiffer than the soil's";
  EXPECT_NE(sim.stableStep().limited_by.find("root"), std::string::npos);
  EXPECT_LE(sim.dt() / sim.rootSubsteps(), s.time.safety * sim.jointStepBound() * (1 + 1e-12));
  EXPECT_GT(sim.rootSubsteps(), 1);

  // Mass scaling raises the joint bound by √scale.
  Scene scaled = s;
  scaled.root.mass_scale = 100;
  Simulation sim2(scaled, test::parkedDisk(), 1.0);
  addRoot(sim2, false, Eigen::Vector2d(0.5, 0.5));
  EXPECT_NEAR(sim2.jointStepBound() / sim.jointStepBound(), 10.0, 1e-9);

  // Too few explicit sub-steps are refused, naming both numbers.
  Scene few = s;
  few.root.substeps = 1;
  Simulation sim3(few, test::parkedDisk(), 1.0);
  try {
    addRoot(sim3, false, Eigen::Vector2d(0.5, 0.5));
    FAIL() << "accepted too few sub-steps";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("root.substeps = 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("joint stability bound"), std::string::npos) << e.what();
  }
}

TEST(RootTimeStep, ASubStepCountAboveTheSafeFractionIsRefusedUnlessUnsafe) {
  Scene s = test::rootScene();
  Simulation probe(s, test::parkedDisk(), 1.0);
  addRoot(probe, false, Eigen::Vector2d(0.5, 0.5));
  const double jb = probe.jointStepBound();
  const int fewest = static_cast<int>(std::ceil(probe.dt() / (kSafeStepFraction * jb)));
  ASSERT_LT(probe.dt() / (fewest - 1), jb) << "one sub-step fewer is still below the bound itself";
  Scene few = s;
  few.root.substeps = fewest - 1;
  Simulation sim(few, test::parkedDisk(), 1.0);
  try {
    addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
    FAIL() << "accepted a joint step above the safe fraction";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("root.substeps = " + std::to_string(fewest - 1)), std::string::npos) << msg;
    EXPECT_NE(msg.find("use root.substeps >= " + std::to_string(fewest)), std::string::npos) << msg;
    EXPECT_NE(msg.find("the joints of a mature element (torsional K'_b = 100"), std::string::npos)
        << msg;
  }
  few.root.substeps = fewest;
  Simulation enough(few, test::parkedDisk(), 1.0);
  EXPECT_NO_THROW(addRoot(enough, false, Eigen::Vector2d(0.5, 0.5)));
  few.root.substeps = fewest - 1;
  few.time.unsafe = 1;
  Simulation unsafe(few, test::parkedDisk(), 1.0);
  addRoot(unsafe, false, Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(unsafe.rootSubsteps(), fewest - 1);
}

}  // namespace
}  // namespace rhizodem

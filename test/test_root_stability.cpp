// Hard cases stay numerically stable: very stiff old joints, bending
// stiffness over six decades, a root pressed against the floor or a wall, a
// grain trapped between root and wall. Each run must end with a finite state
// and bounded overlaps (the step stops with a diagnosis otherwise).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hard_case_report.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/core/errors.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

using test::growTo;

void expectSane(const Simulation& sim, double overlap_bound = 0.2) {
  const Root& r = sim.root();
  for (const RootBody& b : r.bodies) {
    ASSERT_TRUE(b.c.allFinite() && std::isfinite(b.alpha) && b.v.allFinite());
    EXPECT_GT(b.c.y(), -r.radius()) << "a root body went through the floor";
    EXPECT_GT(b.c.x(), -r.radius());
    EXPECT_LT(b.c.x(), sim.boxWidth() + r.radius());
  }
  EXPECT_LT(-sim.lastRootStats().min_gap, overlap_bound * r.radius()) << "root overlap bounded";
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    ASSERT_TRUE(sim.particles().x.col(i).allFinite());
}

// The HARDCASE line: the root overlap at the end (or at the stop) against the guard.
void report(const std::string& name, const Simulation& sim, bool stopped) {
  const double scale = std::min(sim.particles().minRadius(), sim.root().radius());
  test::reportHardCase(name, stopped ? "clean_stop" : "stable",
                       std::max(0.0, -sim.lastRootStats().min_gap / scale) /
                           sim.scene().diagnostics.max_overlap,
                       stopped ? "root overlap at the stop / diagnostics.max_overlap"
                               : "root overlap at the end / diagnostics.max_overlap",
                       sim.particles().size(), sim.stepCount());
}

const Simulation& sample() {
  static const Simulation s = test::smallSample();
  return s;
}

class BendingStiffness : public ::testing::TestWithParam<double> {};

TEST_P(BendingStiffness, GrowthInSoilStaysStableFromSoftToStiff) {
  RootOptions o;
  o.kb = GetParam();
  o.tau_over_tg = 5;
  o.max_depth = GetParam() > 100 ? 4e-3 : 6e-3;
  Simulation sim = test::plantedIn(sample(), o, SceneKind::Grow);
  const GrowthSummary s = runGrowth(sim, {}, nullptr);
  // A very soft root may buckle and run out of time before the depth: both
  // are clean ends.
  EXPECT_TRUE(s.stop_reason == "depth" || (GetParam() < 0.01 && s.stop_reason == "max_time"))
      << s.stop_reason;
  EXPECT_GE(s.elements, 4);
  expectSane(sim);
  char name[64];
  std::snprintf(name, sizeof name, "root_kb_%g_in_soil", GetParam());
  report(name, sim, false);
}

// K_b from 1e-3 to 1e3 times the default 1 N·m.
INSTANTIATE_TEST_SUITE_P(KbOverDefault, BendingStiffness,
                         ::testing::Values(1e-3, 1e-1, 1e1, 1e3));

TEST(RootStability, VeryStiffOldJointsKbRatio1e4) {
  RootOptions o;
  o.kb_ratio = 1e4;
  o.tau_over_tg = 5;
  o.max_depth = 5e-3;
  Simulation sim = test::plantedIn(sample(), o, SceneKind::Grow);
  const GrowthSummary s = runGrowth(sim, {}, nullptr);
  EXPECT_EQ(s.stop_reason, "depth");
  EXPECT_GT(sim.rootSubsteps(), 50) << "the stiff joints are sub-stepped";
  expectSane(sim);
  report("root_kb_ratio_1e4", sim, false);
}

void runFor(Simulation& sim, double seconds) {
  const auto steps = static_cast<std::int64_t>(seconds / sim.dt());
  for (std::int64_t k = 0; k < steps; ++k) stepWithRules(sim);
}

Simulation rootAboveTheFloor(double kb) {
  Scene scene = test::rootScene(kb, 0.05);
  Simulation sim(scene, test::parkedDisk(), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 3e-3));
  // A perfectly straight column on a flat floor cannot choose a side to
  // buckle to (its imperfections are below the resolution of x = 0.5 m): a
  // small spin of the meristem when it meets the floor breaks the symmetry.
  while (sim.lastRootStats().wall_contacts == 0) stepWithRules(sim);
  sim.edit([](Particles&, Root* root) { root->bodies.back().w = 0.1; });
  return sim;
}

TEST(RootStability, ASoftRootPressedAgainstTheFloorBucklesAndStaysStable) {
  Simulation sim = rootAboveTheFloor(0.01);
  runFor(sim, 0.3);  // 15 mm of growth, 12 of them against the floor
  expectSane(sim);
  EXPECT_LT(sim.root().tip().y(), 3 * sim.root().radius()) << "the tip stays on the floor";
  EXPECT_GT(std::fabs(sim.root().tip().x() - 0.5), 2e-3) << "it buckled sideways";
  report("soft_root_on_the_floor", sim, false);
}

TEST(RootStability, AStiffRootPressedAgainstTheFloorStopsWithADiagnosis) {
  // K_b = 1 N·m resists ~K_b/ℓ_g = 1000 N before buckling, far more than the
  // floor's contact spring holds at the overlap bound: the run must stop and
  // say so.
  Simulation sim = rootAboveTheFloor(1.0);
  try {
    runFor(sim, 0.3);
    FAIL() << "no stop";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps the floor"), std::string::npos) << e.what();
  }
  expectSane(sim, sim.scene().diagnostics.max_overlap * 1.1);
  report("stiff_root_on_the_floor", sim, true);
}

TEST(RootStability, RootSqueezedAlongASideWallByAFixedDisk) {
  // The channel between the wall and the disk's reduced surface (1.05 mm) is
  // barely wider than the root (1 mm): the root is pushed onto the wall.
  Scene scene = test::rootScene(0.1, 0.05);
  const double edge = 1.05e-3, rp = 1.5e-3 - 0.5 * 1e-3 / 1.54;
  Simulation sim(scene, test::disksAt({{edge + rp, 0.02, 1.5e-3}}, true), 0.04);
  addRoot(sim, false, Eigen::Vector2d(1.5e-3, 0.025));
  runFor(sim, 0.3);
  expectSane(sim);
  EXPECT_GT(sim.capForce().depth, 10e-3) << "it got through";
  report("root_squeezed_along_a_wall", sim, false);
}

TEST(RootStability, AJammedRootStopsWithADiagnosis) {
  // No room at all between the wall and a fixed disk: the meristem keeps
  // elongating into the disk, the overlap grows, and the run must stop
  // naming the root body, the disk and the bound, not produce garbage.
  Scene scene = test::rootScene(1.0, 0.05);
  const double x0 = 0.6e-3;
  Simulation sim(scene, test::disksAt({{x0 + 1.2e-3, 0.02, 1.5e-3}}, true), 0.04);
  addRoot(sim, false, Eigen::Vector2d(x0, 0.025));
  try {
    runFor(sim, 0.3);
    FAIL() << "the jammed run did not stop";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("root body"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle 0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("max_overlap"), std::string::npos) << msg;
  }
  expectSane(sim, sim.scene().diagnostics.max_overlap * 1.1);
  report("jammed_root", sim, true);
}

TEST(RootStability, GrainTrappedBetweenRootAndWall) {
  Scene scene = test::rootScene(1.0, 0.05);
  // A free grain against the left wall, half in the root's path.
  Simulation sim(scene, test::disksAt({{2.05e-3, 0.02, 2e-3}}, false), 0.04);
  addRoot(sim, false, Eigen::Vector2d(3.5e-3, 0.027));
  runFor(sim, 0.3);
  expectSane(sim);
  EXPECT_GT(sim.particles().x(0, 0), 0.0) << "the grain stays in the box";
  report("grain_trapped_between_root_and_wall", sim, false);
}

}  // namespace
}  // namespace rhizodem

// Simulation::steps(k) takes each step's second half kick with the next
// step's first half kick and drift, in one pass: it must give the bits of k
// calls of step(), for every effect set, through neighbor rebuilds and
// set-asides, and stop an unstable run with whole steps as step() does.
#include <gtest/gtest.h>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/lattice.h"
#include "test_util.h"

namespace rhizodem {
namespace {

using test::effects;

void expectSameState(const Simulation& a, const Simulation& b) {
  ASSERT_EQ(a.stepCount(), b.stepCount());
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().v, b.particles().v);
  EXPECT_EQ(a.particles().theta, b.particles().theta);
  EXPECT_EQ(a.particles().omega, b.particles().omega);
  EXPECT_EQ(a.particles().f, b.particles().f);
  EXPECT_EQ(a.particles().torque, b.particles().torque);
  const NeighborList::State sa = a.neighbors().state(), sb = b.neighbors().state();
  EXPECT_EQ(sa.nb, sb.nb);
  EXPECT_EQ(sa.hist, sb.hist);
  EXPECT_EQ(sa.wall_hist, sb.wall_hist);
  EXPECT_EQ(a.neighbors().builds, b.neighbors().builds);
  EXPECT_EQ(a.neighbors().set_asides, b.neighbors().set_asides);
}

TEST(Steps, GiveTheBitsOfOneStepAtATime) {
  const std::vector<EffectSet> sets = {
      effects({Effect::Damping, Effect::Friction}), effects({Effect::Damping}),
      effects({Effect::Friction}), effects({Effect::Damping, Effect::Friction, Effect::Cohesion})};
  for (const EffectSet& e : sets) {
    Simulation a = test::latticeHeap(e), b = test::latticeHeap(e);
    for (const std::int64_t k : {1, 2, 777, 4000}) {
      a.steps(k);
      for (std::int64_t s = 0; s < k; ++s) b.step();
      expectSameState(a, b);
    }
    EXPECT_GT(a.neighbors().builds, 1) << e.describe();
    EXPECT_GT(a.neighbors().set_asides, 0) << e.describe();
  }
}

TEST(Steps, AnUnstableRunStopsWithWholeSteps) {
  Scene s;
  s.effects = effects({Effect::Damping, Effect::Friction, Effect::Gravity});
  s.particles.count = 60;
  s.particles.columns = 6;
  s.diagnostics.max_overlap = 1e-4;  // a guard that the fall trips
  Lattice lat = triangularLattice(s.particles);
  Simulation a(s, lat.particles, lat.box_width), b(s, lat.particles, lat.box_width);
  EXPECT_THROW(a.steps(200000), SimulationError);
  try {
    for (int k = 0; k < 200000; ++k) b.step();
    FAIL() << "no stop";
  } catch (const SimulationError&) {
  }
  expectSameState(a, b);
}

}  // namespace
}  // namespace rhizodem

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

// A settled heap, one disk kicked: steps(k) skips the neighbor checks that
// could find nothing (NeighborList::update with the drift's travel), and the
// kicked disk's way beyond its bound and half the skin gives the same
// set-asides, rebuilds and bits as k calls of step().
TEST(Steps, SkipOnlyTheNeighborChecksThatFindNothing) {
  const EffectSet e = effects({Effect::Damping, Effect::Friction});
  Simulation a = test::latticeHeap(e);
  a.steps(60000);
  const double skin = a.neighbors().skin();
  const std::int64_t skipped0 = a.neighbors().checks_skipped;
  a.steps(2000);
  EXPECT_GT(a.neighbors().checks_skipped - skipped0, 1000) << "the settled heap skips most checks";
  // A kick that takes the top disk skin/32 in ~20 steps, skin/2 in ~300.
  int top = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    if (a.particles().x(1, i) > a.particles().x(1, top)) top = static_cast<int>(i);
  a.edit([&](Particles& p, Root*) { p.v(0, top) = skin / (32 * 20 * a.dt()); });
  Simulation b = a;
  const std::int64_t skipped1 = a.neighbors().checks_skipped;
  const std::int64_t builds = a.neighbors().builds, asides = a.neighbors().set_asides;
  a.steps(3000);
  for (int s = 0; s < 3000; ++s) b.step();
  expectSameState(a, b);
  EXPECT_GT(a.neighbors().checks_skipped - skipped1, 0);
  EXPECT_EQ(b.neighbors().checks_skipped, skipped1) << "step() checks every time";
  EXPECT_GT(a.neighbors().set_asides, asides);
  EXPECT_GT(a.neighbors().builds, builds);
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

// Simulation::steps(k) takes each step's second half kick with the next
// step's first half kick and drift, in one pass: it must give the bits of k
// calls of step(), for every effect set, through neighbor rebuilds and
// set-asides, and stop an unstable run with whole steps as step() does.
#include <gtest/gtest.h>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth.h"
#include "rhizodem/core/lattice.h"
#include "root_fixture.h"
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

// The lattice heap of test::latticeHeap, its neighbor checks skipped or not.
Simulation heap(EffectSet e, int skip_checks) {
  Scene s;
  s.effects = e.with(Effect::Gravity);
  s.contact.cohesion_mg = 1.0;
  s.particles.count = 60;
  s.particles.columns = 6;
  s.neighbor.skip_checks = skip_checks;
  s.time.safety = 0.1;  // the kick below is sized in steps of this δt
  Lattice lat = triangularLattice(s.particles);
  return Simulation(s, lat.particles, lat.box_width);
}

// A heap settling, then one disk of it kicked: steps(k) and step() skip the
// neighbor checks that could find nothing (NeighborList::update with the
// drift's travel), and the whole run — the fall, the settled heap, the kicked
// disk's way beyond its bound and half the skin — gives the same set-asides,
// rebuilds and bits as checking every step (neighbor.skip_checks = 0).
TEST(Steps, SkipOnlyTheNeighborChecksThatFindNothing) {
  const EffectSet e = effects({Effect::Damping, Effect::Friction});
  Simulation a = heap(e, 1), b = heap(e, 1), c = heap(e, 0);
  a.steps(60000);
  for (int s = 0; s < 60000; ++s) b.step();
  for (int s = 0; s < 60000; ++s) c.step();
  expectSameState(a, c);
  expectSameState(b, c);
  const std::int64_t skipped0 = a.neighbors().checks_skipped;
  EXPECT_GT(skipped0, 0);
  EXPECT_EQ(b.neighbors().checks_skipped, skipped0) << "step() skips the same checks";
  EXPECT_EQ(c.neighbors().checks_skipped, 0);
  a.steps(2000);
  EXPECT_GT(a.neighbors().checks_skipped - skipped0, 1000) << "the settled heap skips most checks";
  for (int s = 0; s < 2000; ++s) b.step();
  for (int s = 0; s < 2000; ++s) c.step();
  // A kick that takes the top disk skin/32 in ~20 steps, skin/2 in ~300.
  const double skin = a.neighbors().skin();
  int top = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    if (a.particles().x(1, i) > a.particles().x(1, top)) top = static_cast<int>(i);
  for (Simulation* sim : {&a, &b, &c})
    sim->edit([&](Particles& p, Root*) { p.v(0, top) = skin / (32 * 20 * a.dt()); });
  const std::int64_t skipped1 = a.neighbors().checks_skipped;
  const std::int64_t builds = a.neighbors().builds, asides = a.neighbors().set_asides;
  a.steps(3000);
  for (int s = 0; s < 3000; ++s) b.step();
  for (int s = 0; s < 3000; ++s) c.step();
  expectSameState(a, c);
  expectSameState(b, c);
  EXPECT_GT(a.neighbors().checks_skipped - skipped1, 0);
  EXPECT_EQ(c.neighbors().checks_skipped, 0);
  EXPECT_GT(a.neighbors().set_asides, asides);
  EXPECT_GT(a.neighbors().builds, builds);
}

// A root growing in the small sample, on its own sub-steps (time.root_respa
// 1: the disks it touches drift in them) and on the soil's step (0): step()
// skips the checks that could find nothing, and the run — planting, the root
// pushing disks, an element maturing — has the bits of checking every step.
TEST(Steps, SkipTheChecksOfARootRunToo) {
  const Simulation sample = test::smallSample();
  for (const int respa : {1, 0}) {
    std::vector<Simulation> sims;
    for (const int skip : {1, 0}) {
      Simulation sim = sample;
      Scene run;
      run.kind = SceneKind::Grow;
      run.effects = sample.scene().effects.with(Effect::Root);
      run.time.root_respa = respa;
      run.neighbor.skip_checks = skip;
      sim.adoptRunScene(run);
      addRoot(sim, false);
      sims.push_back(std::move(sim));
    }
    Simulation &skipping = sims[0], &checking = sims[1];
    const std::int64_t skipped0 = skipping.neighbors().checks_skipped;
    const std::int64_t checked0 = checking.neighbors().checks_skipped;  // the sample's settling
    std::int64_t steps = 0;
    while (checking.root().elements() < 3 && steps < 400000) {
      stepWithRules(skipping);
      stepWithRules(checking);
      ++steps;
    }
    ASSERT_GE(checking.root().elements(), 3) << "respa " << respa << ": no element matured";
    expectSameState(skipping, checking);
    ASSERT_EQ(skipping.root().bodies.size(), checking.root().bodies.size());
    for (std::size_t b = 0; b < checking.root().bodies.size(); ++b) {
      EXPECT_EQ(skipping.root().bodies[b].c, checking.root().bodies[b].c) << b;
      EXPECT_EQ(skipping.root().bodies[b].v, checking.root().bodies[b].v) << b;
    }
    EXPECT_EQ(skipping.capForce().axial, checking.capForce().axial);
    EXPECT_GT(skipping.neighbors().checks_skipped - skipped0, steps / 2) << "respa " << respa;
    EXPECT_EQ(checking.neighbors().checks_skipped, checked0);
    EXPECT_GT(checking.lastRootStats().particle_contacts + checking.neighbors().set_asides, 0);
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

// The root's optional effects: self-contact and gravity act only when the
// scene names them.
#include <gtest/gtest.h>

#include <cmath>

#include "root_fixture.h"

namespace rhizodem {
namespace {

// A root folded back on itself: bodies 1–2 go down, 3–4 come back up 0.6 mm
// to the side, so bodies 1 and 4 (not adjacent) overlap.
Root foldedRoot() {
  RootOptions o;
  Root r(o, false, Eigen::Vector2d(0.5, 0.5), 1e6, 0.01);
  RootBody proto = r.bodies[1];
  r.bodies.resize(1);
  const double l = o.element_length;
  const double dirs[4] = {-M_PI / 2, 0.0, M_PI / 2, M_PI / 2};
  Eigen::Vector2d p(0.5, 0.5);
  for (double a : dirs) {
    RootBody b = proto;
    b.alpha = a;
    b.length = a == 0.0 ? 0.6e-3 : l;
    b.c = p + 0.5 * b.length * b.axis();
    p = b.c + 0.5 * b.length * b.axis();
    r.bodies.push_back(b);
  }
  r.rest.assign(r.bodies.size(), 0.0);
  return r;
}

RootForceStats foldedForces(EffectSet effects, Root& r) {
  RootCoupling c;
  ContactCoefficients coef;
  coef.kn = 1e6;
  coef.dt = 1e-6;
  coef.box_width = 1.0;
  c.configure(coef, effects, 0.3e-3, 0.0, 0.4, 4e-4, Eigen::Vector2d(0.0, -9.81));
  Particles none;
  NeighborList soil;
  soil.configure(4e-4, 0.0, 1.0);
  soil.build(none);
  c.build(r, none, soil);
  return c.forces(r, none);
}

TEST(RootEffects, SelfContactPushesNonAdjacentElementsApartOnlyWhenNamed) {
  const EffectSet base = EffectSet().with(Effect::Elastic).with(Effect::Damping).with(Effect::Root);
  Root off = foldedRoot();
  const RootForceStats s_off = foldedForces(base, off);
  EXPECT_EQ(s_off.self_contacts, 0);
  for (const RootBody& b : off.bodies) EXPECT_EQ(b.f_slow.norm(), 0.0);

  Root on = foldedRoot();
  const RootForceStats s_on = foldedForces(base.with(Effect::RootSelfContact), on);
  EXPECT_GT(s_on.self_contacts, 0);
  // Body 1 (going down at x = 0.5) is pushed left, body 4 (coming up at
  // x = 0.5006) right; forces are equal and opposite.
  EXPECT_LT(on.bodies[1].f_slow.x(), 0.0);
  EXPECT_GT(on.bodies[4].f_slow.x(), 0.0);
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  for (const RootBody& b : on.bodies) total += b.f_slow;
  EXPECT_NEAR(total.norm(), 0.0, 1e-9 * on.bodies[1].f_slow.norm());
}

TEST(RootEffects, GravityActsOnTheRootOnlyWhenNamed) {
  const EffectSet base = EffectSet().with(Effect::Elastic).with(Effect::Root);
  Root off = foldedRoot();
  foldedForces(base, off);
  Root on = foldedRoot();
  foldedForces(base.with(Effect::RootGravity), on);
  double weight = 0, fy_on = 0, fy_off = 0;
  for (std::size_t b = 1; b < on.bodies.size(); ++b) {
    weight += on.bodies[b].mass * 9.81;
    fy_on += on.bodies[b].f_slow.y();
    fy_off += off.bodies[b].f_slow.y();
  }
  EXPECT_EQ(fy_off, 0.0);
  EXPECT_NEAR(fy_on, -weight, 1e-12 * weight);
  EXPECT_EQ(on.bodies[0].f_slow.norm(), 0.0) << "the seed is immobile";
}

TEST(RootEffects, ARootThatSagsUnderItsWeightOnlyWithRootGravity) {
  // A horizontal-ish start is not possible (the seed points down), so check
  // the axial stretch of the elongational springs under the root's weight.
  for (bool gravity : {false, true}) {
    Scene s = test::rootScene(1.0, 0.05);
    if (gravity) s.effects = s.effects.with(Effect::RootGravity);
    Simulation sim(s, test::parkedDisk(), 1.0);
    addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
    const auto steps = static_cast<std::int64_t>(0.1 / sim.dt());
    for (std::int64_t k = 0; k < steps; ++k) stepWithRules(sim);
    const double grown = sim.root().growthRate() * sim.time();
    const double stretch = (0.5 - sim.root().tip().y()) - grown;
    if (gravity)
      EXPECT_GT(stretch, 1e-12) << "the hanging root is stretched by its weight";
    else
      EXPECT_NEAR(stretch, 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace rhizodem

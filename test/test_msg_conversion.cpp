// Core ↔ message conversion round trips, bit for bit.
#include <gtest/gtest.h>

#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/ros/msg_conversion.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

TEST(MsgConversion, SimTimeIsStepTimesDtAndNeverZero) {
  EXPECT_EQ(simTime(0, 1e-6).toNSec(), 1u);
  EXPECT_EQ(simTime(1000, 2e-6).toNSec(), 2000000u);
  EXPECT_EQ(simTime(4368714, 2.01382e-06).toSec(), std::round(4368714 * 2.01382e-06 * 1e9) / 1e9);
}

TEST(MsgConversion, ParticleStatesRoundTrip) {
  const Simulation sim = test::smallSample();
  const Particles& p = sim.particles();
  const ParticleStates m = toMsg(p, sim.stepCount(), simTime(sim.stepCount(), sim.dt()));
  EXPECT_EQ(m.step, sim.stepCount());
  EXPECT_EQ(m.header.frame_id, "map");
  const Particles q = fromMsg(m, sim.scene().particles.density);
  ASSERT_EQ(q.size(), p.size());
  EXPECT_EQ(q.x, p.x);
  EXPECT_EQ(q.v, p.v);
  EXPECT_EQ(q.theta, p.theta);
  EXPECT_EQ(q.omega, p.omega);
  EXPECT_EQ(q.radius, p.radius);
  EXPECT_EQ(q.mass, p.mass);
  ParticleStates bad = m;
  bad.vx.pop_back();
  EXPECT_THROW(fromMsg(bad, 2600), ConfigError);
}

TEST(MsgConversion, ContactForcesRoundTrip) {
  const Simulation sim = test::smallSample();
  const auto net = contactNetwork(sim);
  ASSERT_GT(net.size(), 100u);
  const auto back = fromMsg(toMsg(net, sim.stepCount(), simTime(sim.stepCount(), sim.dt())));
  ASSERT_EQ(back.size(), net.size());
  for (std::size_t k = 0; k < net.size(); ++k) {
    EXPECT_EQ(back[k].i, net[k].i);
    EXPECT_EQ(back[k].j, net[k].j);
    EXPECT_EQ(back[k].fn, net[k].fn);
    EXPECT_EQ(back[k].ft, net[k].ft);
    EXPECT_EQ(back[k].cx, net[k].cx);
    EXPECT_EQ(back[k].cy, net[k].cy);
  }
}

TEST(MsgConversion, CapForceRoundTripAndRootState) {
  RootOptions o;
  o.tau_over_tg = 5;
  o.max_depth = 4e-3;
  Simulation sim = test::plantedIn(test::smallSample(), o, SceneKind::Grow);
  runGrowth(sim, {}, nullptr);
  const CapForce& c = sim.capForce();
  const CapForce back = fromMsg(toMsg(c, simTime(c.step, sim.dt())), c.time);
  EXPECT_EQ(back.step, c.step);
  EXPECT_EQ(back.axial, c.axial);
  EXPECT_EQ(back.force, c.force);
  EXPECT_EQ(back.contacts, c.contacts);
  EXPECT_EQ(back.tip, c.tip);
  EXPECT_EQ(back.depth, c.depth);
  EXPECT_EQ(back.elements, c.elements);
  const RootState rs = toMsg(sim.root(), sim.stepCount(), simTime(sim.stepCount(), sim.dt()));
  EXPECT_EQ(rs.elements, sim.root().elements());
  ASSERT_EQ(rs.joint_x.size(), static_cast<std::size_t>(rs.elements) + 1);
  EXPECT_EQ(rs.joint_x.back(), sim.root().tip().x());
  EXPECT_EQ(rs.angle.size(), static_cast<std::size_t>(rs.elements));
}

}  // namespace
}  // namespace rhizodem

// Core ↔ message conversion round trips, bit for bit.
#include <gtest/gtest.h>

#include <set>

#include "rhizodem/core/growth.h"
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
  // A recorded pass of a planted root: pairs, walls and root contacts, every part.
  RootOptions o;
  o.tau_over_tg = 5;
  o.max_depth = 4e-3;
  Simulation sim = test::plantedIn(test::smallSample(), o, SceneKind::Grow);
  sim.setContactRecordInterval(7);
  while (sim.stepCount() < 700 || sim.capForce().contacts == 0) stepWithRules(sim);
  while (sim.stepCount() % 7 != 0) stepWithRules(sim);
  const ContactNetwork net = contactNetwork(sim);
  ASSERT_TRUE(net.exact);
  ASSERT_GT(net.contacts.size(), 100u);
  std::set<ContactKind> kinds;
  for (const ContactRecord& r : net.contacts) kinds.insert(r.kind);
  EXPECT_TRUE(kinds.count(ContactKind::Pair) && kinds.count(ContactKind::Wall) &&
              kinds.count(ContactKind::Root));
  const ContactForces m = toMsg(net, sim.stepCount(), simTime(sim.stepCount(), sim.dt()));
  EXPECT_TRUE(m.exact);
  const ContactNetwork back = fromMsg(m);
  EXPECT_TRUE(back.exact);
  ASSERT_EQ(back.contacts.size(), net.contacts.size());
  for (std::size_t k = 0; k < net.contacts.size(); ++k) {
    const ContactRecord &a = back.contacts[k], &b = net.contacts[k];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.i, b.i);
    EXPECT_EQ(a.j, b.j);
    EXPECT_EQ(a.fn, b.fn);
    EXPECT_EQ(a.fd, b.fd);
    EXPECT_EQ(a.fc, b.fc);
    EXPECT_EQ(a.ft, b.ft);
    EXPECT_EQ(a.sliding, b.sliding);
    EXPECT_EQ(a.cx, b.cx);
    EXPECT_EQ(a.cy, b.cy);
    EXPECT_EQ(a.nx, b.nx);
    EXPECT_EQ(a.ny, b.ny);
    EXPECT_EQ(a.ax, b.ax);
    EXPECT_EQ(a.ay, b.ay);
    EXPECT_EQ(a.bx, b.bx);
    EXPECT_EQ(a.by, b.by);
  }
  ContactForces bad = m;
  bad.damping_force.pop_back();
  EXPECT_THROW(fromMsg(bad), ConfigError);
  bad = m;
  bad.kind[0] = 9;
  EXPECT_THROW(fromMsg(bad), ConfigError);
  // Not recorded at this step: read off the state, and said so.
  stepWithRules(sim);
  EXPECT_FALSE(toMsg(contactNetwork(sim), sim.stepCount(), simTime(sim.stepCount(), sim.dt())).exact);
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

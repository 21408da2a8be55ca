// The contact reports: a recorded force pass gives every contact (pairs,
// walls, the root's) with parts that add up to the forces the pass applied,
// the cap force among them; recording changes nothing in the run.
#include <gtest/gtest.h>

#include <cmath>

#include "rhizodem/core/growth.h"
#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/lattice.h"
#include "root_fixture.h"

namespace rhizodem {
namespace {

Eigen::Vector2d forceOnI(const ContactRecord& c) {
  const Eigen::Vector2d n(c.nx, c.ny), t(-c.ny, c.nx);
  return c.normal() * n + c.ft * t;
}

Simulation planted(bool respa, EffectSet extra = EffectSet()) {
  RootOptions o;
  o.tau_over_tg = 5;
  o.max_depth = 4e-3;
  Simulation sample = test::smallSample();
  Scene run;
  run.kind = SceneKind::Grow;
  run.effects = EffectSet(sample.scene().effects.with(Effect::Root).bits() | extra.bits());
  run.root = o;
  run.time.root_respa = respa ? 1 : 0;
  sample.adoptRunScene(run);
  sample.setContactRecordInterval(5);
  addRoot(sample, false);
  return sample;
}

// Steps until the meristem touches disks, then to a recorded step.
void growIntoTheSoil(Simulation& sim) {
  while (sim.stepCount() < 2000 || sim.capForce().contacts < 2) stepWithRules(sim);
  while (sim.stepCount() % sim.contactRecordInterval() != 0) stepWithRules(sim);
}

// Each particle's force is gravity plus its contacts' (non-respa: the root's
// too); each root body's its contacts'; the cap force the meristem's.
void expectPartsAddUp(const Simulation& sim, bool root_in_particle_forces) {
  const ContactNetwork net = contactNetwork(sim);
  ASSERT_TRUE(net.exact);
  const Particles& p = sim.particles();
  const Root& root = sim.root();
  Eigen::Matrix2Xd f = sim.gravity() * p.mass.transpose();
  Eigen::VectorXd scale = p.mass * sim.gravity().norm();
  std::vector<Eigen::Vector2d> fb(root.bodies.size(), Eigen::Vector2d::Zero());
  Eigen::Vector2d cap = Eigen::Vector2d::Zero();
  int counts[5] = {0, 0, 0, 0, 0}, cap_contacts = 0;
  for (const ContactRecord& c : net.contacts) {
    const Eigen::Vector2d fi = forceOnI(c);
    ++counts[static_cast<int>(c.kind)];
    switch (c.kind) {
      case ContactKind::Pair:
        f.col(c.i) += fi;
        f.col(c.j) -= fi;
        scale[c.i] += fi.norm();
        scale[c.j] += fi.norm();
        break;
      case ContactKind::Wall:
        f.col(c.i) += fi;
        scale[c.i] += fi.norm();
        break;
      case ContactKind::Root:
        if (root_in_particle_forces) f.col(c.i) += fi;
        scale[c.i] += fi.norm();
        fb[c.j] -= fi;
        if (static_cast<std::size_t>(c.j) == root.meristemIndex()) {
          cap -= fi;
          ++cap_contacts;
        }
        break;
      case ContactKind::RootWall: fb[c.i] += fi; break;
      case ContactKind::RootSelf:
        fb[c.i] += fi;
        fb[c.j] -= fi;
        break;
    }
    // The branch line joins i's side to j's side along the normal.
    const Eigen::Vector2d branch(c.ax - c.bx, c.ay - c.by);
    if (c.kind != ContactKind::RootWall) {
      EXPECT_GT(branch.dot(Eigen::Vector2d(c.nx, c.ny)), 0.0);
    }
    EXPECT_NEAR(std::hypot(c.nx, c.ny), 1.0, 1e-12);
    EXPECT_LE(c.fc, 0.0);
  }
  EXPECT_EQ(counts[0], sim.lastForceStats().pair_contacts);
  EXPECT_EQ(counts[1], sim.lastForceStats().wall_contacts);
  EXPECT_EQ(counts[2], sim.lastRootStats().particle_contacts);
  EXPECT_EQ(counts[3], sim.lastRootStats().wall_contacts);
  EXPECT_EQ(counts[4], sim.lastRootStats().self_contacts);
  EXPECT_GT(counts[2], 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_LE((f.col(i) - p.f.col(i)).norm(), 1e-9 * scale[i]) << "particle " << i;
  for (std::size_t b = 0; b < root.bodies.size(); ++b) {
    const bool weighs = sim.scene().effects.has(Effect::RootGravity) && root.bodies[b].inv_mass > 0;
    const Eigen::Vector2d g =
        weighs ? Eigen::Vector2d(root.bodies[b].mass * sim.gravity()) : Eigen::Vector2d::Zero();
    EXPECT_LE((fb[b] + g - root.bodies[b].f_slow).norm(),
              1e-9 * (root.bodies[b].f_slow.norm() + 1e-12))
        << "root body " << b;
  }
  EXPECT_EQ(cap_contacts, sim.capForce().contacts);
  EXPECT_GT(cap.norm(), 0.0);
  EXPECT_LE((cap - sim.capForce().force).norm(), 1e-12 * sim.capForce().force.norm());
}

TEST(ContactReport, RecordedPartsAddUpToThePassPlainStep) {
  Simulation sim = planted(false);
  growIntoTheSoil(sim);
  expectPartsAddUp(sim, true);
  // Damping is on in this scene: some contacts have a dashpot part.
  int damped = 0;
  for (const ContactRecord& c : contactNetwork(sim).contacts) damped += c.fd != 0.0;
  EXPECT_GT(damped, 0);
}

TEST(ContactReport, RecordedPartsAddUpToThePassRespa) {
  Simulation sim = planted(true, EffectSet().with(Effect::RootGravity));
  growIntoTheSoil(sim);
  expectPartsAddUp(sim, false);
}

TEST(ContactReport, OutsideARecordedStepTheStateIsReadWithoutDashpots) {
  Simulation sim = planted(true);
  growIntoTheSoil(sim);
  const ContactNetwork exact = contactNetwork(sim);
  const ContactNetwork state = stateContactNetwork(sim);
  EXPECT_FALSE(state.exact);
  ASSERT_EQ(state.contacts.size(), exact.contacts.size());
  for (std::size_t k = 0; k < state.contacts.size(); ++k) {
    EXPECT_EQ(state.contacts[k].fd, 0.0);
    EXPECT_DOUBLE_EQ(state.contacts[k].fn, exact.contacts[k].fn);
  }
  stepWithRules(sim);
  EXPECT_FALSE(contactNetwork(sim).exact);
}

TEST(ContactReport, CohesivePairsWithinTheDebondingReachAreListed) {
  Scene s;
  s.effects = test::effects({Effect::Damping, Effect::Cohesion, Effect::Gravity});
  s.contact.cohesion_mg = 1.0;
  s.particles.count = 60;
  s.particles.columns = 6;
  Lattice lat = triangularLattice(s.particles);
  Simulation sim(s, lat.particles, lat.box_width);
  sim.setContactRecordInterval(1000);
  sim.run(20000);
  const ContactNetwork net = contactNetwork(sim);
  ASSERT_TRUE(net.exact);
  Eigen::Matrix2Xd f = sim.gravity() * sim.particles().mass.transpose();
  for (const ContactRecord& c : net.contacts) {
    if (c.kind == ContactKind::Pair) {
      EXPECT_EQ(c.fc, -sim.coefficients().fc);
      f.col(c.i) += forceOnI(c);
      f.col(c.j) -= forceOnI(c);
    } else {
      EXPECT_EQ(c.fc, 0.0);  // walls are cohesionless
      f.col(c.i) += forceOnI(c);
    }
  }
  EXPECT_EQ(static_cast<std::int64_t>(net.contacts.size()),
            sim.lastForceStats().pair_contacts + sim.lastForceStats().wall_contacts);
  const double mg = sim.particles().meanMass() * sim.scene().gravity;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    ASSERT_LE((f.col(i) - sim.particles().f.col(i)).norm(), 1e-9 * 100 * mg) << "particle " << i;
}

TEST(ContactReport, RecordingChangesNothingInTheRun) {
  Simulation a = planted(true), b = planted(true);
  b.setContactRecordInterval(0);
  for (int k = 0; k < 3000; ++k) {
    stepWithRules(a);
    stepWithRules(b);
  }
  EXPECT_EQ(test::stateHash(a.particles()), test::stateHash(b.particles()));
  EXPECT_EQ(a.capForce().force, b.capForce().force);
  EXPECT_EQ(a.root().tip(), b.root().tip());
  EXPECT_EQ(a.recordedContacts().step, 3000);
  EXPECT_EQ(b.recordedContacts().step, 0);  // addRoot's pass, before the interval was cleared
}

}  // namespace
}  // namespace rhizodem

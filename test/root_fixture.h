// Builders for the root tests: scenes with a root, fixed or free disks, and
// a stand-alone RESPA driver for a Root without soil.
#pragma once

#include <cmath>

#include "rhizodem/core/growth.h"
#include "rhizodem/core/lattice.h"
#include "rhizodem/core/root.h"
#include "rhizodem/core/sedimentation.h"
#include "test_util.h"

namespace rhizodem::test {

constexpr double kDown = -M_PI / 2;

// A grow scene without soil gravity (disks stay where they are put).
inline Scene rootScene(double kb = 1.0, double growth_rate = 0.05) {
  Scene s;
  s.kind = SceneKind::Grow;
  s.effects = effects({Effect::Damping, Effect::Friction, Effect::Root});
  s.root.kb = kb;
  s.root.growth_rate = growth_rate;
  return s;
}

// A disk that can be fixed in place.
inline Particles disksAt(std::initializer_list<std::array<double, 3>> list, bool fixed) {
  Particles p = disks(list);
  if (fixed) {
    p.inv_mass.setZero();
    p.inv_inertia.setZero();
  }
  return p;
}

// A far-away parked disk, for runs "in empty space".
inline Particles parkedDisk() { return disksAt({{0.95, 0.95, 1e-3}}, true); }

// Steps until the tip is `depth` below the seed bottom (or `max_steps`).
inline void growTo(Simulation& sim, double depth, std::int64_t max_steps = 5000000) {
  for (std::int64_t k = 0; k < max_steps && sim.capForce().depth < depth; ++k) stepWithRules(sim);
}

// Drives a Root alone: RESPA steps with an optional constant force at the tip.
struct RootDriver {
  Root root;
  double dt;
  int substeps;

  RootDriver(const RootOptions& o, double u_g, double kn = 1e6)
      : root(o, false, Eigen::Vector2d(0.5, 0.5), kn, u_g) {
    dt = 0.5 * root.jointStepBound();
    substeps = 1;
  }
  void applyTipLoad(const Eigen::Vector2d& f) {
    for (RootBody& b : root.bodies) {
      b.f_slow.setZero();
      b.t_slow = 0;
    }
    RootBody& m = root.bodies.back();
    const Eigen::Vector2d arm = root.tip() - m.c;
    m.f_slow = f;
    m.t_slow = arm.x() * f.y() - arm.y() * f.x();
  }
  void step(const Eigen::Vector2d& load, bool grow) {
    applyTipLoad(load);
    root.kickSlow(0.5 * dt);
    root.integrateJoints(dt, substeps);
    if (grow) root.grow(dt);
    applyTipLoad(load);
    root.kickSlow(0.5 * dt);
  }
  // Grows (no load) until `n` mature elements and a fresh meristem exist.
  void growStraight(int n) {
    while (root.elements() < n + 1) step(Eigen::Vector2d::Zero(), true);
  }
  void run(double seconds, const Eigen::Vector2d& load, bool grow) {
    const auto steps = static_cast<std::int64_t>(seconds / dt);
    for (std::int64_t k = 0; k < steps; ++k) step(load, grow);
  }
};

// A small settled sample for runs in soil (200 disks, 10 columns), prepared
// at time.safety `safety`.
inline Simulation smallSample(double safety = Scene().time.safety) {
  Scene s;
  s.particles.count = 200;
  s.particles.columns = 10;
  s.time.safety = safety;
  return sediment(s, nullptr);
}

// The small sample with a root planted (kind: grow or penetrometer).
inline Simulation plantedIn(const Simulation& sample, const RootOptions& o, SceneKind kind) {
  Simulation sim = sample;
  Scene run;
  run.kind = kind;
  run.effects = sample.scene().effects.with(Effect::Root);
  run.root = o;
  sim.adoptRunScene(run);
  addRoot(sim, kind == SceneKind::Penetrometer);
  return sim;
}

}  // namespace rhizodem::test

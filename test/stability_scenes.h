// Tiny scenes in which one mode of the stable-step bounds is excited on its
// own, run at a chosen fraction of the bound (time.unsafe past the refusal):
// the soil contact, a joint spring, a root contact (test_step_stability).
#pragma once

#include <cmath>
#include <cstdint>

#include "rhizodem/core/growth.h"
#include "rhizodem/core/errors.h"
#include "root_fixture.h"

namespace rhizodem::test {

// How a run at a fraction of its bound ended.
struct StabilityRun {
  bool stopped = false;       // a SimulationError ended it
  std::string message;        // the error, if any
  bool finite = true;         // every particle and root body finite at the end
  std::int64_t steps = 0;     // steps done
  double max_overlap = 0;     // largest soil or root overlap seen, in units of its guard's scale
};

inline bool allFinite(const Simulation& sim) {
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (!sim.particles().x.col(i).allFinite() || !sim.particles().v.col(i).allFinite())
      return false;
  if (sim.hasRoot())
    for (const RootBody& b : sim.root().bodies)
      if (!b.c.allFinite() || !std::isfinite(b.alpha) || !b.v.allFinite() || !std::isfinite(b.w))
        return false;
  return true;
}

inline StabilityRun runSteps(Simulation& sim, std::int64_t steps) {
  StabilityRun r;
  try {
    const double r_min = sim.particles().minRadius();
    const double scale = sim.hasRoot() ? std::min(r_min, sim.root().radius()) : r_min;
    for (; r.steps < steps; ++r.steps) {
      stepWithRules(sim);
      r.max_overlap = std::max(r.max_overlap, -sim.lastForceStats().min_gap / r_min);
      if (sim.hasRoot()) r.max_overlap = std::max(r.max_overlap, -sim.lastRootStats().min_gap / scale);
    }
  } catch (const SimulationError& e) {
    r.stopped = true;
    r.message = e.what();
  }
  r.finite = allFinite(sim);
  return r;
}

// (a) The soil contact: a free disk squeezed between two fixed disks of its
// own size along x, no gravity and no friction. Its normal mode has
// ω² = 2 K_n/m, the two-equal-disks mode of stableStep.
// The squeeze (0.3 R) is larger than the growth an unstable run needs to reach
// the overlap guard (0.5 R), so both contacts stay closed: with one of them
// open the disk would rattle on the other, a softer mode.
constexpr double kSoilR = 1.5e-3, kSoilSqueeze = 0.3 * kSoilR;

inline Scene soilContactScene(bool damping) {
  Scene s;
  s.effects = damping ? effects({Effect::Damping}) : effects({});
  return s;
}

inline Particles squeezedDisk() {
  const double a = 2 * kSoilR - kSoilSqueeze;
  Particles p = disks({{0.5 - a, 0.5, kSoilR}, {0.5, 0.5, kSoilR}, {0.5 + a, 0.5, kSoilR}});
  for (int i : {0, 2}) p.inv_mass[i] = p.inv_inertia[i] = 0.0;
  return p;
}

inline double soilContactBound(bool damping) {
  return Simulation(soilContactScene(damping), squeezedDisk(), 1.0).stableStep().bound;
}

inline Simulation soilContactAt(double fraction, bool damping) {
  Scene s = soilContactScene(damping);
  s.time.dt = fraction * soilContactBound(damping);
  s.time.unsafe = 1;
  Simulation sim(s, squeezedDisk(), 1.0);
  sim.edit([](Particles& p, Root*) { p.v(0, 1) = 0.01; });  // the kick that starts the oscillation
  return sim;
}

// (b) A joint spring: a root growing in empty space at one joint sub-step
// per step of δt = fraction · the joint bound; the torsion of its mature
// elements between two K'_b joints is the mode of the bound.
inline Scene jointScene() {
  Scene s = rootScene(1.0, 0.1);
  s.root.substeps = 1;
  s.root.contact_substeps = 1;  // with time.root_respa too, the joint step is δt
  s.time.unsafe = 1;
  return s;
}

inline double jointBound() {
  Simulation sim(jointScene(), parkedDisk(), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  return sim.jointStepBound();
}

// Grown straight to 5 elements (a straight root does not excite the
// torsion), then one mature element is given a spin.
inline Simulation jointAt(double fraction) {
  Scene s = jointScene();
  s.time.dt = fraction * jointBound();
  Simulation sim(s, parkedDisk(), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  while (sim.root().elements() < 5) stepWithRules(sim);
  sim.edit([](Particles&, Root* root) { root->bodies[2].w = 1.0; });  // the kick that starts the oscillation
  return sim;
}

// (c) A root contact: a meristem held by joint springs too weak to matter,
// on the soil's step (time.root_respa = 0) or on the sub-step (= 1),
// squeezed between two fixed disks along x, frictionless. Its mode has
// ω² = 2 K_n/m_r; the root-contact bound has K_n (1/m_r + 1/m_p), the same
// mode when m_p ≈ m_r, so the disks are given 1.1 × the meristem's mass
// (then the root contact, not the disks, sets the bound).
// The squeeze is 0.3 min(R_min, R_r), as in (a).
constexpr double kRootDiskR = 1e-3, kRootSqueeze = 0.3 * 0.5e-3;

inline Scene rootContactScene(bool respa) {
  Scene s;
  s.kind = SceneKind::Grow;
  s.time.root_respa = respa ? 1 : 0;
  s.effects = effects({Effect::Damping, Effect::Root});
  s.root.kb = 1e-6;
  s.root.kb_ratio = 1;
  s.root.ke_over_kn = 1e-4;
  s.root.growth_rate = 1e-6;
  return s;
}

inline Particles disksBesideTheSeed(const RootOptions& o) {
  const double rr = o.diameter / 2, reduced = kRootDiskR - 0.5 * o.diameter / o.gap_ratio;
  const double meristem_mass = o.density * M_PI * rr * rr;
  const double density = 1.1 * meristem_mass / (M_PI * kRootDiskR * kRootDiskR);
  const double a = rr + reduced - kRootSqueeze;
  Particles p = disks({{0.5 - a, 0.5, kRootDiskR}, {0.5 + a, 0.5, kRootDiskR}}, density);
  p.inv_mass.setZero();
  p.inv_inertia.setZero();
  return p;
}

// The root contact's bound: what sets δt without time.root_respa, the
// sub-step with it.
inline double rootContactBound(bool respa) {
  const Scene s = rootContactScene(respa);
  Simulation sim(s, disksBesideTheSeed(s.root), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  return respa ? sim.stepPolicy().root_contact.bound : sim.stableStep().bound;
}

// With time.root_respa one root-contact sub-step per step, so that it is δt.
inline Simulation rootContactAt(double fraction, bool respa) {
  Scene s = rootContactScene(respa);
  s.time.dt = fraction * rootContactBound(respa);
  s.time.unsafe = 1;
  if (respa) s.root.contact_substeps = 1;
  Simulation sim(s, disksBesideTheSeed(s.root), 1.0);
  addRoot(sim, false, Eigen::Vector2d(0.5, 0.5));
  // The kick that starts the oscillation: 5 mm/s grows to the guard within a
  // few steps at 1.5 × the bound, and the contact's overlap gets there before
  // the joint's stretch (with 10 mm/s and the forces of the kicked state,
  // edit's, the joint's stretch got there first, at step 6).
  sim.edit([](Particles&, Root* root) { root->bodies.back().v.x() = 0.005; });
  return sim;
}

}  // namespace rhizodem::test

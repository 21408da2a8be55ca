// The value a run advances (docs/DESIGN.md, "State, measurements,
// checkpoint"): the disks, the soil's contact store (the neighbor list with
// its tangential spring histories), the root with its own contact store, the
// step counter, and what the last force pass left that the next step reads.
// Simulation (the stepper) advances a World it is given (step(World&)) or
// its own; measurements read it through `Simulation::world()` or the
// accessors; a checkpoint is the World's own saved form (World::save,
// World::restore: WorldState) with the stepper's timers beside it
// (Simulation::State). What the scene and set-up give — the coefficients, δt
// and the sub-step levels, the chosen kernel — is the stepper's, not the
// world's.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "rhizodem/core/contact_law.h"
#include "rhizodem/core/energy_ledger.h"
#include "rhizodem/core/neighbor_list.h"
#include "rhizodem/core/particles.h"
#include "rhizodem/core/root.h"
#include "rhizodem/core/root_coupling.h"

namespace rhizodem {

// Totals over the run of what the force passes did (see ForceStats).
struct EffectCounters {
  std::int64_t friction_evals = 0, cohesion_evals = 0, contact_evals = 0;
};

// Everything of a World that a step reads and earlier steps wrote: the step
// counter, the particles' motion and last forces (velocity Verlet kicks with
// them), the neighbor list in full, the root, its pair list and cap force, the
// root's contact forces on the disks that carry over to the next step's first
// sub-step kick (time.root_respa), the energy budget and the counters. What
// the scene, the sample and planting give (masses, radii, the root's
// parameters, the cell grid derived from positions) is not in it: a restart
// builds the World as the run did, then restores this into it.
struct WorldState {
  std::int64_t step = 0;
  Eigen::Matrix2Xd x, v, f;
  Eigen::VectorXd theta, omega, torque;
  NeighborList::State neighbors;
  ForceStats last;
  EffectCounters counters;
  bool has_root = false;
  Root::State root;
  RootCoupling::State coupling;
  RootForceStats root_stats;
  CapForce cap;
  Eigen::Matrix2Xd fast_f;
  Eigen::VectorXd fast_t;
  EnergyLedger::State ledger;
};

struct World {
  std::int64_t step = 0;  // the clock: t = step · δt
  Particles particles;    // motion, last forces and torques (velocity Verlet kicks with them)
  NeighborList contacts;  // the soil's pairs and walls with their spring histories
  std::optional<Root> root;
  RootCoupling root_contacts;  // the root's pairs with disks, walls and itself, their histories
  CapForce cap;                // the cap force of the last force pass
  // The root's contact forces on the disks that carry over to the next
  // step's first sub-step kick (time.root_respa).
  Eigen::Matrix2Xd fast_f;
  Eigen::VectorXd fast_t;
  ForceStats last;           // what the last soil force pass saw
  RootForceStats root_stats; // ... and the last root force pass
  EffectCounters counters;
  EnergyLedger ledger;       // the soil's energy budget (diagnostics.energy)

  WorldState save() const;
  // Continues from `s`, a saved form of this same run's World (same sample
  // and root). ConfigError naming `what` (e.g. the checkpoint file) when it
  // cannot be one: another particle count, a root where there is none, or
  // arrays that do not fit; the World may then be partly restored and must
  // not be stepped.
  void restore(WorldState s, const std::string& what);
};

}  // namespace rhizodem

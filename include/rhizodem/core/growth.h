// A root-growth (or penetrometer) run to its end, with running statistics of
// the cap force (docs/MODEL.md §7.6, §8.2).
#pragma once

#include <functional>
#include <string>

#include "rhizodem/core/simulation.h"

namespace rhizodem {

struct GrowthSummary {
  std::string stop_reason;   // "depth", "floor", "max_time", "interrupted"
  std::int64_t steps = 0;    // steps of the growth run
  double time = 0;           // simulated growth time [s]
  double tg = 0;             // t_g = √(⟨d⟩/g) [s]
  double mg = 0;             // ⟨m⟩ g [N]
  double growth_rate = 0;    // u_g [m/s]
  double depth = 0;          // final tip depth below the surface [m]
  int elements = 0;
  std::int64_t samples = 0;  // cap-force records with the tip below the surface
  double mean_f = 0, std_f = 0, max_f = 0;  // axial cap force over those records [N]
  double mean_d = 0;         // ⟨d⟩ [m]
  // diagnostics.energy = 1: the soil's energy budget over the run [J/m]
  // (energy_ledger.h); `energy` is false otherwise.
  bool energy = false;
  double energy_root_work = 0, energy_stored_change = 0, energy_damping = 0,
         energy_tangential = 0, energy_residual = 0;
};

struct GrowthProgress {
  CapForce cap;
  double mean_f = 0;     // running ⟨F⟩ [N]
  double fraction = 0;   // of the way to the stop depth
  double wall_seconds = 0;
  double steps_per_second = 0;
};

// The growth loop's running statistics of the axial cap force over the
// records with the tip below the surface (Welford's mean and M2), and the
// step the run started at: what a checkpoint keeps of the loop.
struct GrowthStats {
  std::int64_t start_step = 0;
  std::int64_t samples = 0;
  double mean = 0, m2 = 0, max = 0;  // [N], [N²], [N]
};

// How a driver takes part in the loop without a call out of a step: a
// restarted run gives the statistics it saved, and `between_steps` (if set)
// is called after every step that did not end the run, with the statistics
// up to that step; returning false ends the run there (stop_reason
// "interrupted": the state is then that of a run that goes on, e.g. to be
// checkpointed).
struct GrowthControl {
  const GrowthStats* resume = nullptr;
  std::function<bool(const GrowthStats&)> between_steps;
};

// Runs until the tip is root.max_depth below the surface, or within
// root.floor_margin_d ⟨d⟩ of the floor, or root.max_time passed (stop_reason
// says which). The observer sees every cap-force record (root.record_interval)
// and every new element; the progress callback about every diagnostics interval.
GrowthSummary runGrowth(Simulation& sim, const RootObserver& user,
                        const std::function<void(const GrowthProgress&)>& progress,
                        const GrowthControl& control = {});

std::string formatGrowthSummary(const GrowthSummary& s);

}  // namespace rhizodem

// A root-growth (or penetrometer) run to its end, with running statistics of
// the cap force (docs/MODEL.md §7.6, §8.2).
#pragma once

#include <chrono>
#include <functional>
#include <optional>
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

// The growth run's running statistics of the axial cap force over the
// records with the tip below the surface (Welford's mean and M2), and the
// step the run started at: what a checkpoint keeps of the loop.
struct GrowthStats {
  std::int64_t start_step = 0;
  std::int64_t samples = 0;
  double mean = 0, m2 = 0, max = 0;  // [N], [N²], [N]
};

// The in-process answer to the root's growth requests, for drivers that need
// no other (the batch run, tests, tools): the scene's own GrowthRules.
// addRoot plants the root (Simulation::plantRoot) and answers its Start
// request; stepWithRules takes one whole step, answering a Mature request.
void addRoot(Simulation& sim, bool rigid, std::optional<Eigen::Vector2d> seed = std::nullopt);
StepEvents stepWithRules(Simulation& sim);

// One root run's protocol (docs/MODEL.md §8.2) as the driver sees it, apart
// from the stepper: it reads the simulation after every completed step and
// keeps the cap force's statistics and the stop rules. A driver's loop:
//
//   GrowthRun run(sim);                         // the root planted and answered
//   while (run.stopReason().empty()) {
//     StepEvents e = sim.step();
//     if (e.growth) e = sim.answerGrowth(rules.decide(*e.growth));  // or a ROS round trip
//     run.afterStep(e);                         // statistics, stop rules
//     …records (e.record_due), shape (e.new_element), checkpoints…
//   }
//   GrowthSummary s = run.summary();            // "interrupted" if stopped before a rule said so
class GrowthRun {
 public:
  // `resume`: the statistics a checkpoint saved (ConfigError if they do not
  // fit the simulation's step). ConfigError without a planted root.
  explicit GrowthRun(const Simulation& sim, const GrowthStats* resume = nullptr);
  // After a completed step (e.stepped): adds a record (e.record_due, the tip
  // below the surface) to the statistics and applies the stop rules.
  void afterStep(const StepEvents& e);
  // "depth", "floor", "max_time" once a rule says stop; "" until then.
  const std::string& stopReason() const { return stop_; }
  const GrowthStats& stats() const { return st_; }
  // Whether the progress is due after this step (every diagnostics.interval
  // steps, and at the stop).
  bool progressDue() const;
  GrowthProgress progress() const;
  GrowthSummary summary() const;

 private:
  const Simulation& sim_;
  GrowthStats st_;
  std::string stop_;
  double growth_rate_ = 0, max_time_ = 0, floor_y_ = 0;
  std::int64_t step0_ = 0;
  std::chrono::steady_clock::time_point t0_;
};

// What runGrowth reports to whoever listens (a test, a tool).
struct RootObserver {
  std::function<void(const CapForce&)> on_cap;               // every record_interval steps
  std::function<void(std::int64_t step, const Root&)> on_new_element;  // the root's shape
};

// The whole loop above, answered in-process (GrowthRules of the scene), to
// the stop: the observer sees every cap-force record and every new element,
// the progress callback about every diagnostics interval.
GrowthSummary runGrowth(Simulation& sim, const RootObserver& observer,
                        const std::function<void(const GrowthProgress&)>& progress,
                        const GrowthStats* resume = nullptr);

std::string formatGrowthSummary(const GrowthSummary& s);

}  // namespace rhizodem

// Sample preparation (docs/MODEL.md §9): settling to the equilibrium criterion and
// the removal–relaxation protocol for packing-fraction control.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rhizodem/core/simulation.h"

namespace rhizodem {

// Progress of a long phase, for a progress line.
struct Progress {
  std::string phase;
  Diagnostics diag;
  double fraction = 0;     // of the phase's budget (max time) or of the removals
  double wall_seconds = 0; // since the phase began
};
using ProgressFn = std::function<void(const Progress&)>;

struct SettleResult {
  bool settled = false;
  double time = 0;      // simulated time spent [s]
  std::int64_t steps = 0;
};

// Runs until ⟨|v|⟩ < speed_ratio·√(g⟨d⟩) has held for hold_tg·t_g, or throws
// SimulationError when settle.max_time passes first.
SettleResult settle(Simulation& sim, const std::string& phase, const ProgressFn& progress);

// A settled bed from the scene's lattice.
Simulation sediment(const Scene& scene, const ProgressFn& progress);

struct RemovalRecord {
  int removed = 0;           // N*
  int particles = 0;
  double phi = 0;            // Φ in the window
  std::vector<double> layers;
  double settle_time = 0;    // relaxation time after this removal [s]
};

// Where a removal–relaxation stands after relaxation `done` (0: poured and
// settled with friction on): all it needs to go on with the same bits as
// had it never stopped.
struct RemovalPoint {
  std::vector<std::uint64_t> removed;  // the index relaxation k removed, k = 1 … done()
  std::uint64_t rng = 0;               // the removal draw's generator state
  std::vector<RemovalRecord> rows;     // rows 0 … done
  Simulation::State state;
  int done() const { return static_cast<int>(removed.size()); }
};

// Pours with μ = pour_mu (particles and walls), settles, restores contact.mu
// and contact.mu_wall, then removes one
// random disk at a time and relaxes; records Φ(N*) (row 0 = before removal).
// `reached`, when given, is called at row 0 and after every relaxation (a
// checkpoint). With `from` (a point of this same scene, `sim` freshly built
// from its lattice) the protocol goes on after relaxation from->done; `row`
// is then called for the rows after it only. ConfigError naming `what` when
// `from` cannot be a point of this run.
std::vector<RemovalRecord> removalRelaxation(
    Simulation& sim, const ProgressFn& progress,
    const std::function<void(const RemovalRecord&)>& row, const RemovalPoint* from = nullptr,
    const std::function<void(const RemovalPoint&)>& reached = {}, const std::string& what = "");

RemovalRecord measurePacking(const Simulation& sim, int removed);

}  // namespace rhizodem

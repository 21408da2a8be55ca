#include "rhizodem/core/sedimentation.h"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <sstream>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/lattice.h"
#include "rhizodem/core/packing.h"

namespace rhizodem {
namespace {

double meanSpeedRatio(const Simulation& sim) {
  const Particles& p = sim.particles();
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p.v.col(i).norm();
  return s / p.size() / std::sqrt(sim.scene().gravity * p.meanDiameter());
}

}  // namespace

SettleResult settle(Simulation& sim, const std::string& phase, const ProgressFn& progress) {
  const SettleOptions& o = sim.scene().settle;
  if (!(sim.scene().gravity > 0))
    throw ConfigError(phase + ": gravity = " + std::to_string(sim.scene().gravity) +
                      " m/s^2; settling needs gravity > 0 (its criterion is settle.speed_ratio " +
                      "sqrt(g<d>) held for settle.hold_tg sqrt(<d>/g))");
  const double tg = sim.relaxationTime();
  const double dt = sim.dt();
  const auto check = std::max<std::int64_t>(1, std::llround(o.check_tg * tg / dt));
  const auto hold = std::max<std::int64_t>(1, std::llround(o.hold_tg * tg / dt));
  const auto budget = std::llround(o.max_time / dt);
  const auto interval = std::max(1, sim.scene().diagnostics.interval);
  const auto t0 = std::chrono::steady_clock::now();
  SettleResult res;
  std::int64_t quiet = 0;
  while (res.steps < budget) {
    for (std::int64_t k = 0; k < check;) {
      // As many steps at once as there are to the next progress line.
      const std::int64_t due = progress ? interval - sim.stepCount() % interval : check - k;
      const std::int64_t n = std::min(check - k, due);
      sim.steps(n);
      k += n;
      res.steps += n;
      if (progress && sim.stepCount() % interval == 0) {
        Progress pr;
        pr.phase = phase;
        pr.diag = sim.diagnostics();
        pr.fraction = static_cast<double>(res.steps) / budget;
        pr.wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        progress(pr);
      }
    }
    const double ratio = meanSpeedRatio(sim);
    if (!std::isfinite(ratio))
      throw SimulationError("unstable run: non-finite mean speed at step " +
                            std::to_string(sim.stepCount()) + " during " + phase);
    quiet = ratio < o.speed_ratio ? quiet + check : 0;
    if (quiet >= hold) {
      res.settled = true;
      break;
    }
  }
  res.time = res.steps * dt;
  if (!res.settled) {
    std::ostringstream os;
    os << phase << ": not settled after settle.max_time = " << o.max_time
       << " s (mean speed " << meanSpeedRatio(sim) << " sqrt(g<d>), criterion "
       << o.speed_ratio << " held for " << o.hold_tg << " t_g); raise settle.max_time";
    throw SimulationError(os.str());
  }
  return res;
}

Simulation sediment(const Scene& scene, const ProgressFn& progress) {
  Lattice lat = triangularLattice(scene.particles);
  const double width = scene.box.width > 0 ? scene.box.width : lat.box_width;
  Simulation sim(scene, std::move(lat.particles), width);
  settle(sim, "sediment", progress);
  return sim;
}

RemovalRecord measurePacking(const Simulation& sim, int removed) {
  const Particles& p = sim.particles();
  const DiagnosticOptions& d = sim.scene().diagnostics;
  const Window w = measurementWindow(p, sim.boxWidth(), d.window_margin_d * p.meanDiameter());
  RemovalRecord r;
  r.removed = removed;
  r.particles = static_cast<int>(p.size());
  r.phi = packingFraction(p, w);
  r.layers = layerPackingFractions(p, w, d.layers);
  return r;
}

std::vector<RemovalRecord> removalRelaxation(
    Simulation& sim, const ProgressFn& progress,
    const std::function<void(const RemovalRecord&)>& row, const RemovalPoint* from,
    const std::function<void(const RemovalPoint&)>& reached, const std::string& what) {
  const Scene& scene = sim.scene();
  const double mu = scene.contact.mu, mu_wall = scene.contact.mu_wall;
  std::vector<RemovalRecord> out;
  std::vector<std::uint64_t> removed;
  Rng rng(scene.particles.seed ^ 0x5EEDF00Dull);
  if (from) {
    const int n = scene.removal.removals;
    if (from->done() > n || from->rows.size() != from->removed.size() + 1)
      throw ConfigError(what + ": a point after relaxation " + std::to_string(from->done()) +
                        " with " + std::to_string(from->rows.size()) +
                        " rows; this scene has removal.removals = " + std::to_string(n));
    sim.setFriction(mu, mu_wall);
    for (std::uint64_t i : from->removed) {
      if (i >= sim.particles().size())
        throw ConfigError(what + ": removes disk " + std::to_string(i) + " of " +
                          std::to_string(sim.particles().size()));
      sim.removeParticle(i);
    }
    sim.restoreState(from->state, what);
    out = from->rows;
    removed = from->removed;
    rng = Rng(from->rng);
  } else {
    // Pour without friction anywhere (walls included: a frictional wall would
    // spin disks up, and frictionless neighbours could never stop them).
    sim.setFriction(scene.removal.pour_mu, scene.removal.pour_mu);
    char phase[64];
    std::snprintf(phase, sizeof phase, "pour (mu = %g)", scene.removal.pour_mu);
    settle(sim, phase, progress);
    sim.setFriction(mu, mu_wall);
    settle(sim, "friction on", progress);
    out.push_back(measurePacking(sim, 0));
    if (row) row(out.back());
  }
  const auto point = [&] {
    if (reached)
      reached(RemovalPoint{removed, rng.state(), out, sim.state()});
  };
  if (!from) point();
  for (int k = static_cast<int>(removed.size()) + 1; k <= scene.removal.removals; ++k) {
    // A random disk of the bulk: one whose centre is in the measurement window.
    const Particles& p = sim.particles();
    const Window w = measurementWindow(
        p, sim.boxWidth(), scene.diagnostics.window_margin_d * p.meanDiameter());
    std::vector<std::size_t> bulk;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.x(0, i) > w.x0 && p.x(0, i) < w.x1 && p.x(1, i) > w.y0 && p.x(1, i) < w.y1)
        bulk.push_back(i);
    if (bulk.empty())
      throw SimulationError("removal " + std::to_string(k) +
                            ": no disk left inside the measurement window");
    removed.push_back(bulk[rng.below(bulk.size())]);
    sim.removeParticle(removed.back());
    const SettleResult s = settle(sim, "relax " + std::to_string(k) + "/" +
                                           std::to_string(scene.removal.removals),
                                  progress);
    out.push_back(measurePacking(sim, k));
    out.back().settle_time = s.time;
    if (row) row(out.back());
    point();
  }
  return out;
}

}  // namespace rhizodem

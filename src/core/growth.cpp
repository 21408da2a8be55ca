#include "rhizodem/core/growth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth_limits.h"
#include "rhizodem/core/growth_rules.h"

namespace rhizodem {

void addRoot(Simulation& sim, bool rigid, std::optional<Eigen::Vector2d> seed) {
  const GrowthRequest start = sim.plantRoot(rigid, seed);
  sim.answerGrowth(GrowthRules(sim.scene().root).decide(start));
}

StepEvents stepWithRules(Simulation& sim) {
  const StepEvents e = sim.step();
  if (!e.growth) return e;
  return sim.answerGrowth(GrowthRules(sim.scene().root).decide(*e.growth));
}

GrowthRun::GrowthRun(const Simulation& sim, const GrowthStats* resume) : sim_(sim) {
  if (!sim.hasRoot() || sim.plantingOpen())
    throw ConfigError("GrowthRun: the simulation has no planted root (plantRoot, answered)");
  const RootOptions& o = sim.scene().root;
  growth_rate_ = sim.root().growthRate();
  max_time_ = growthTimeLimit(o, growth_rate_);
  floor_y_ = o.floor_margin_d * sim.particles().meanDiameter();
  st_.start_step = sim.stepCount();
  if (resume) {
    st_ = *resume;
    if (st_.start_step < 0 || st_.start_step > sim.stepCount() || st_.samples < 0)
      throw ConfigError("runGrowth: the statistics to resume from (start step " +
                        std::to_string(st_.start_step) + ", " + std::to_string(st_.samples) +
                        " records) do not fit a run at step " + std::to_string(sim.stepCount()));
  }
  step0_ = sim.stepCount();
  t0_ = std::chrono::steady_clock::now();
}

void GrowthRun::afterStep(const StepEvents& e) {
  if (!e.stepped) return;
  const CapForce& c = sim_.capForce();
  if (e.record_due && c.depth > 0) {
    ++st_.samples;
    const double d = c.axial - st_.mean;
    st_.mean += d / st_.samples;
    st_.m2 += d * (c.axial - st_.mean);
    st_.max = st_.samples == 1 ? c.axial : std::max(st_.max, c.axial);
  }
  const RootOptions& o = sim_.scene().root;
  const double elapsed = sim_.time() - st_.start_step * sim_.dt();
  if (c.depth >= o.max_depth) stop_ = "depth";
  else if (c.tip.y() - sim_.root().radius() <= floor_y_) stop_ = "floor";
  else if (elapsed >= max_time_) stop_ = "max_time";
}

bool GrowthRun::progressDue() const {
  return sim_.stepCount() % std::max(1, sim_.scene().diagnostics.interval) == 0 || !stop_.empty();
}

GrowthProgress GrowthRun::progress() const {
  GrowthProgress p;
  p.cap = sim_.capForce();
  p.mean_f = st_.mean;
  p.fraction = std::clamp(p.cap.depth / sim_.scene().root.max_depth, 0.0, 1.0);
  p.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  p.steps_per_second = (sim_.stepCount() - step0_) / std::max(p.wall_seconds, 1e-9);
  return p;
}

GrowthSummary GrowthRun::summary() const {
  const Simulation& sim = sim_;
  GrowthSummary s;
  s.stop_reason = stop_.empty() ? "interrupted" : stop_;
  s.tg = sim.relaxationTime();
  s.mean_d = sim.particles().meanDiameter();
  s.mg = sim.particles().meanMass() * sim.scene().gravity;
  s.growth_rate = growth_rate_;
  s.steps = sim.stepCount() - st_.start_step;
  s.time = s.steps * sim.dt();
  s.depth = sim.capForce().depth;
  s.elements = sim.root().elements();
  s.samples = st_.samples;
  s.max_f = st_.max;
  s.mean_f = st_.mean;
  s.std_f = s.samples > 1 ? std::sqrt(st_.m2 / (s.samples - 1)) : 0.0;
  if (const EnergyLedger* e = sim.energyLedger(); e && e->started()) {
    s.energy = true;
    s.energy_root_work = e->rootWork();
    s.energy_stored_change = e->now().stored() - e->initial();
    s.energy_damping = e->damping();
    s.energy_tangential = e->tangential();
    s.energy_residual = e->residual();
  }
  return s;
}

GrowthSummary runGrowth(Simulation& sim, const RootObserver& observer,
                        const std::function<void(const GrowthProgress&)>& progress,
                        const GrowthStats* resume) {
  GrowthRun run(sim, resume);
  const GrowthRules rules(sim.scene().root);
  while (run.stopReason().empty()) {
    StepEvents e = sim.step();
    if (e.growth) e = sim.answerGrowth(rules.decide(*e.growth));
    if (e.new_element && observer.on_new_element) observer.on_new_element(sim.stepCount(), sim.root());
    if (e.record_due && observer.on_cap) observer.on_cap(sim.capForce());
    run.afterStep(e);
    if (progress && run.progressDue()) progress(run.progress());
  }
  return run.summary();
}

std::string formatGrowthSummary(const GrowthSummary& s) {
  std::ostringstream os;
  os.precision(6);
  // With gravity = 0 (the core API allows it; scene files do not) there is
  // no t_g or <m>g to scale by: those keys are left out rather than inf.
  const bool scaled = s.mg > 0 && std::isfinite(s.tg) && s.tg > 0;
  os << "stop_reason: " << s.stop_reason << "\n"
     << "steps: " << s.steps << "\n"
     << "time: " << s.time << "  # s\n";
  if (scaled) os << "time_tg: " << s.time / s.tg << "  # t / t_g\n";
  os << "growth_rate: " << s.growth_rate << "  # m/s (u_g)\n"
     << "depth: " << s.depth << "  # m below the surface\n"
     << "depth_d: " << s.depth / s.mean_d << "  # in <d>\n"
     << "elements: " << s.elements << "\n"
     << "records_below_surface: " << s.samples << "\n";
  if (scaled)
    os << "mean_force_mg: " << s.mean_f / s.mg << "  # <F> / <m>g\n"
       << "std_force_mg: " << s.std_f / s.mg << "\n"
       << "max_force_mg: " << s.max_f / s.mg << "\n";
  os << "mean_force: " << s.mean_f << "  # N per unit thickness\n"
     << "mg: " << std::setprecision(17) << s.mg << "  # <m>g, N (every digit: forces are divided by it)\n";
  if (s.energy) {
    os << std::setprecision(6)
       << "# the soil's energy budget over the run, J/m (diagnostics.energy):\n"
       << "energy_root_work: " << s.energy_root_work << "  # done on the disks by the root\n"
       << "energy_stored_change: " << s.energy_stored_change
       << "  # kinetic + gravitational + contact springs and bonds, end - start\n"
       << "energy_damping: " << s.energy_damping << "  # dissipated by normal damping\n"
       << "energy_tangential: " << s.energy_tangential
       << "  # dissipated by sliding and tangential damping\n"
       << "energy_residual: " << s.energy_residual
       << "  # stored change + dissipated - root work: the integration's error\n";
    if (s.energy_root_work > 0)
      os << "energy_residual_ratio: " << s.energy_residual / s.energy_root_work
         << "  # residual / root work\n";
  }
  return os.str();
}

}  // namespace rhizodem

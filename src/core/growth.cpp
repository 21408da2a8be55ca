#include "rhizodem/core/growth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "rhizodem/core/errors.h"
#include "rhizodem/core/growth_limits.h"

namespace rhizodem {

GrowthSummary runGrowth(Simulation& sim, const RootObserver& user,
                        const std::function<void(const GrowthProgress&)>& progress,
                        const GrowthControl& control) {
  if (!sim.hasRoot()) throw ConfigError("runGrowth: the simulation has no root (call addRoot)");
  const RootOptions& o = sim.scene().root;
  const Root& root = sim.root();
  GrowthSummary s;
  s.tg = sim.relaxationTime();
  s.mean_d = sim.particles().meanDiameter();
  s.mg = sim.particles().meanMass() * sim.scene().gravity;
  s.growth_rate = root.growthRate();
  const double max_time = growthTimeLimit(o, s.growth_rate);
  const double floor_y = o.floor_margin_d * s.mean_d;
  GrowthStats st;
  st.start_step = sim.stepCount();
  if (control.resume) {
    st = *control.resume;
    if (st.start_step < 0 || st.start_step > sim.stepCount() || st.samples < 0)
      throw ConfigError("runGrowth: the statistics to resume from (start step " +
                        std::to_string(st.start_step) + ", " + std::to_string(st.samples) +
                        " records) do not fit a run at step " + std::to_string(sim.stepCount()));
  }
  const std::int64_t start = st.start_step;
  const int interval = std::max(1, sim.scene().diagnostics.interval);
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t step0 = sim.stepCount();
  RootObserver obs = user;
  obs.on_cap = [&](const CapForce& c) {
    if (user.on_cap) user.on_cap(c);
    if (c.depth <= 0) return;
    ++st.samples;
    const double d = c.axial - st.mean;
    st.mean += d / st.samples;
    st.m2 += d * (c.axial - st.mean);
    st.max = st.samples == 1 ? c.axial : std::max(st.max, c.axial);
  };
  sim.setRootObserver(obs);
  for (;;) {
    sim.step();
    const CapForce& c = sim.capForce();
    const double elapsed = sim.time() - start * sim.dt();
    if (c.depth >= o.max_depth) s.stop_reason = "depth";
    else if (c.tip.y() - root.radius() <= floor_y) s.stop_reason = "floor";
    else if (elapsed >= max_time) s.stop_reason = "max_time";
    if (progress && (sim.stepCount() % interval == 0 || !s.stop_reason.empty())) {
      GrowthProgress p;
      p.cap = c;
      p.mean_f = st.mean;
      p.fraction = std::clamp(c.depth / o.max_depth, 0.0, 1.0);
      p.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      p.steps_per_second = (sim.stepCount() - step0) / std::max(p.wall_seconds, 1e-9);
      progress(p);
    }
    if (!s.stop_reason.empty()) break;
    if (control.between_steps && !control.between_steps(st)) {
      s.stop_reason = "interrupted";
      break;
    }
  }
  sim.setRootObserver({});
  s.steps = sim.stepCount() - start;
  s.time = s.steps * sim.dt();
  s.depth = sim.capForce().depth;
  s.elements = root.elements();
  s.samples = st.samples;
  s.max_f = st.max;
  s.mean_f = st.mean;
  s.std_f = s.samples > 1 ? std::sqrt(st.m2 / (s.samples - 1)) : 0.0;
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

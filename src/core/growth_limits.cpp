#include "rhizodem/core/growth_limits.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rhizodem/core/errors.h"

namespace rhizodem {

// 100 steps per element: the meristem's length (and by default its mass)
// changes by at most 1 % of ℓ_g per step, and a new element, which resets the
// meristem and remodels the joints, stays a rare event. The default root
// takes about 5.2e4 steps per element (u_g δt = 1.9e-8 m at δt 5.49e-6 s).
// Below one step per element a new element starts every step and the
// carried excess length grows forever.
const double kMinStepsPerElement = 100;
// 1 %: pushing into a grain that does not give way, the tip needs 50 steps to
// reach the overlap guard (diagnostics.max_overlap, 0.5 by default), so the
// contact force is resolved; the default root advances 3.8e-5 R_r per step.
// An automatic δt is capped at this advance (tipAdvanceStepLimit): a capped run
// needs max_depth / (0.01 min(R_min, R_r)) steps, 2000 for 10 mm in the
// reference soil, so the cap never makes it long; a given time.dt is refused.
const double kMaxTipAdvance = 0.01;

namespace {

// The length the tip's advance per step is measured in: min(R_min, R_r).
double tipScale(const RootOptions& o, double r_min) { return std::min(r_min, 0.5 * o.diameter); }

}  // namespace

double tipAdvanceStepLimit(const RootOptions& o, double u_g, double r_min) {
  if (!(u_g > 0)) return INFINITY;
  const double largest = kMaxTipAdvance * tipScale(o, r_min);
  double dt = largest / u_g;
  while (u_g * dt > largest) dt = std::nextafter(dt, 0.0);  // the check below must pass at the cap
  return dt;
}

double growthTimeLimit(const RootOptions& o, double u_g) {
  return o.max_time > 0 ? o.max_time : 3.0 * o.max_depth / u_g;
}

void checkGrowthLimits(const GrowthLimitInputs& in) {
  const RootOptions& o = in.root;
  const double per_step = in.u_g * in.dt;
  std::ostringstream os;
  os << "u_g = " << in.u_g << " m/s and δt = " << in.dt << " s (the tip grows " << per_step
     << " m per step)";
  const std::string growth = os.str();
  if (!in.rigid && o.element_length < kMinStepsPerElement * per_step) {
    std::ostringstream e;
    e << "root.element_length = " << o.element_length << " m is less than " << kMinStepsPerElement
      << " growth steps: with " << growth << " an element takes "
      << o.element_length / per_step << " steps; allowed: root.element_length >= "
      << kMinStepsPerElement * per_step << " m, or a smaller u_g (root.growth_rate, root.tau_over_tg)";
    throw ConfigError(e.str());
  }
  const double scale = tipScale(o, in.r_min);
  if (per_step > kMaxTipAdvance * scale) {
    std::ostringstream e;
    e << "root growth rate u_g = " << in.u_g << " m/s (root.growth_rate or root.tau_over_tg): with "
      << growth << " the tip advances " << per_step / scale << " min(R_min, R_r) per step; allowed: at most "
      << kMaxTipAdvance << " min(R_min, R_r) = " << kMaxTipAdvance * scale
      << " m per step, i.e. u_g <= " << kMaxTipAdvance * scale / in.dt << " m/s";
    throw ConfigError(e.str());
  }
  const double steps = std::floor(growthTimeLimit(o, in.u_g) / in.dt);
  if (o.record_interval > steps) {
    std::ostringstream e;
    e << "root.record_interval = " << o.record_interval << " steps is longer than the whole run ("
      << steps << " steps of δt = " << in.dt << " s in the time limit "
      << growthTimeLimit(o, in.u_g) << " s, root.max_time or 3 root.max_depth / u_g): no cap force "
      << "would be recorded; allowed: root.record_interval <= " << steps;
    throw ConfigError(e.str());
  }
}

}  // namespace rhizodem

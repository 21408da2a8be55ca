// Root options that only make sense together with the run's δt and growth
// rate u_g, checked when the root is planted (Simulation::plantRoot and its answer), before
// the first step: a refusal names the key, its value and the bound it breaks.
#pragma once

#include "rhizodem/core/scene.h"

namespace rhizodem {

// An element must take at least this many steps to grow: ℓ_g ≥ k u_g δt.
extern const double kMinStepsPerElement;
// The tip may advance at most this fraction of min(R_min, R_r) per step.
extern const double kMaxTipAdvance;

// The largest δt at which the tip advances at most kMaxTipAdvance
// min(R_min, R_r) per step (infinite when u_g = 0): an automatic δt is capped
// at it (chooseStepPolicy), a given time.dt above it is refused.
double tipAdvanceStepLimit(const RootOptions& o, double u_g, double r_min);

// root.max_time, or 3 root.max_depth / u_g when it is 0 [s].
double growthTimeLimit(const RootOptions& o, double u_g);

struct GrowthLimitInputs {
  const RootOptions& root;
  bool rigid;       // a penetrometer bar (never matures)
  double u_g;       // the growth rules' rate [m/s]
  double dt;        // the run's step [s]
  double r_min;     // smallest particle radius [m]
};

// ConfigError unless: ℓ_g ≥ kMinStepsPerElement u_g δt (a growing root);
// u_g δt ≤ kMaxTipAdvance min(R_min, R_r); root.record_interval ≤ the steps
// of growthTimeLimit. (root.max_depth < ℓ_g is allowed: a run that ends
// before its first element matures is short, not wrong; the sweeps' timing
// runs grow 0.5 mm.)
void checkGrowthLimits(const GrowthLimitInputs& in);

}  // namespace rhizodem

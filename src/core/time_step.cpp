#include "rhizodem/core/time_step.h"

#include <cmath>
#include <sstream>

#include "rhizodem/core/errors.h"

namespace rhizodem {

// Measured (test/test_step_stability.cpp): the single modes the bounds are
// made of go unstable at 1.0–1.35 × their bound (soil contact 1.0 undamped,
// 1.1 damped; root contact 1.1; joint 1.35), and stop with a diagnosis. A
// settled bed is worse and silent: its disks, squeezed by several contacts,
// heat up from 0.66 × the bound (0.64 stays at rest) with every overlap still
// small, so no guard fires. Half the bound stays below that onset.
const double kSafeStepFraction = 0.5;

StableStep stableStep(double m_min, double kn, double kt, double alpha_n, bool damping,
                      bool friction) {
  StableStep s;
  const double wn2 = 2.0 * kn / m_min;
  const double wt2 = friction ? 6.0 * kt / m_min : 0.0;
  s.omega_max = std::sqrt(std::max(wn2, wt2));
  s.limited_by = wt2 > wn2 ? "tangential contact spring K_t on the lightest disk (with spin)"
                           : "normal contact spring K_n on the lightest disk";
  const double zeta = damping ? alpha_n : 0.0;
  s.bound = 2.0 / s.omega_max * (std::sqrt(1.0 + zeta * zeta) - zeta);
  return s;
}

double chooseTimeStep(const StableStep& s, const TimeOptions& t) {
  if (!(t.dt > 0.0)) return t.safety * s.bound;
  const double largest = kSafeStepFraction * s.bound;
  if (t.dt > largest && !t.unsafe) {
    std::ostringstream os;
    os << "time.dt = " << t.dt << " s exceeds " << kSafeStepFraction << " x the stable bound "
       << s.bound << " s (set by the " << s.limited_by << "); the largest allowed is time.dt = "
       << largest << " s, or 0 for the default " << t.safety
       << " x bound (time.unsafe: 1 runs it anyway and records that it did)";
    throw ConfigError(os.str());
  }
  return t.dt;
}

int chooseSubsteps(double dt, const StableStep& joint, int requested, const TimeOptions& t) {
  if (!std::isfinite(joint.bound)) return requested > 0 ? requested : 1;
  if (requested <= 0) return std::max(1, static_cast<int>(std::ceil(dt / (t.safety * joint.bound))));
  const double largest = kSafeStepFraction * joint.bound;
  if (dt / requested > largest && !t.unsafe) {
    std::ostringstream os;
    os << "root.substeps = " << requested << " gives a joint step δt/substeps = "
       << dt / requested << " s above " << kSafeStepFraction
       << " x the joint stability bound " << joint.bound << " s (set by " << joint.limited_by
       << "); the largest allowed joint step is " << largest << " s: use root.substeps >= "
       << std::ceil(dt / largest)
       << ", 0 (automatic) or raise root.mass_scale (time.unsafe: 1 runs it anyway and records "
          "that it did)";
    throw ConfigError(os.str());
  }
  return requested;
}

}  // namespace rhizodem

#include "rhizodem/core/time_step.h"

#include <cmath>
#include <sstream>

#include "rhizodem/core/errors.h"

namespace rhizodem {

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

double chooseTimeStep(const StableStep& s, double requested, double safety) {
  if (requested > 0.0) {
    if (requested > s.bound) {
      std::ostringstream os;
      os << "time.dt = " << requested << " s exceeds the stable bound " << s.bound
         << " s (set by the " << s.limited_by << "); use time.dt <= " << s.bound
         << " or 0 for the default " << safety << " x bound";
      throw ConfigError(os.str());
    }
    return requested;
  }
  return safety * s.bound;
}

}  // namespace rhizodem

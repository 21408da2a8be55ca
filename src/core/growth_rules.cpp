#include "rhizodem/core/growth_rules.h"

#include <cmath>
#include <sstream>
#include <string>

#include "rhizodem/core/errors.h"

namespace rhizodem {

GrowthCommand GrowthRules::decide(const GrowthRequest& r) const {
  const std::size_t bodies = r.angle.size();
  if (bodies < 2)
    throw ConfigError("growth request at step " + std::to_string(r.step) + ": " +
                      std::to_string(bodies) + " root body angles, need the seed and a meristem");
  GrowthCommand c;
  c.step = r.step;
  c.growth_rate = opt_.growth_rate > 0 ? opt_.growth_rate
                                       : r.mean_diameter / (opt_.tau_over_tg * r.relaxation_time);
  // Only the Start command's rate is used (a Mature request may carry no soil
  // scales). t_g = √(⟨d⟩/g) is infinite with gravity = 0: τ/t_g gives no speed.
  if (r.kind == GrowthRequest::Kind::Start && !(opt_.growth_rate > 0) &&
      !(std::isfinite(c.growth_rate) && c.growth_rate > 0)) {
    std::ostringstream os;
    os << "root.growth_rate must be given (> 0) when gravity is 0: u_g = <d> / (root.tau_over_tg"
       << " t_g) with t_g = sqrt(<d>/g) = " << r.relaxation_time << " s gives u_g = "
       << c.growth_rate << " m/s";
    throw ConfigError(os.str());
  }
  const std::size_t joints = r.kind == GrowthRequest::Kind::Start ? bodies - 1 : bodies;
  c.rest.assign(joints + 1, 0.0);
  c.stiffness.assign(joints + 1, opt_.kb * opt_.kb_ratio);
  c.stiffness[0] = 0.0;
  c.stiffness[joints] = opt_.kb;
  if (r.kind == GrowthRequest::Kind::Mature)
    for (std::size_t k = 1; k < bodies; ++k) c.rest[k] = r.angle[k - 1] - r.angle[k];
  return c;
}

}  // namespace rhizodem

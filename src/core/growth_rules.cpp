#include "rhizodem/core/growth_rules.h"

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

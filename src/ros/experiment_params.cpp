#include "rhizodem/ros/experiment_params.h"

#include "rhizodem/core/errors.h"

namespace rhizodem {

ExperimentScene readExperimentScene(ParamReader& params) {
  ExperimentScene e;
  e.path = params.existingFile("scene");
  const struct {
    const char* param;
    const char* key;
    const char* unit;
  } overrides[] = {{"kb", "root.kb", "N m/rad (K_b)"},
                   {"gap_ratio", "root.gap_ratio", "- (s = d_root / d_gap)"},
                   {"seed_x", "root.seed_x", "- (fraction of the box width)"},
                   {"max_depth", "root.max_depth", "m"}};
  for (const auto& o : overrides)
    if (const auto v = params.optionalNumber(o.param, sceneKeyRange(o.key), o.unit))
      e.overrides.emplace_back(o.key, *v);
  try {
    e.scene = loadScene(e.path, e.overrides);
  } catch (const ConfigError& err) {
    std::string from;
    for (const auto& [key, v] : e.overrides) from += " " + key + " = " + paramText(v);
    throw ParamError(std::string(err.what()) +
                     (from.empty() ? "" : " (with the launch overrides:" + from + ")"));
  }
  if (e.scene.kind != SceneKind::Grow && e.scene.kind != SceneKind::Penetrometer)
    throw ParamError("parameter ~scene = '" + e.path + "': scene: " + sceneKindName(e.scene.kind) +
                     ", the node graph runs scene: grow or scene: penetrometer");
  return e;
}

}  // namespace rhizodem

#include "rhizodem/core/scene.h"

namespace rhizodem {

std::string sceneKindName(SceneKind k) {
  switch (k) {
    case SceneKind::Sediment: return "sediment";
    case SceneKind::Removal: return "removal";
    case SceneKind::Grow: return "grow";
    case SceneKind::Penetrometer: return "penetrometer";
  }
  return "unknown";
}

}  // namespace rhizodem

#include "rhizodem/core/errors.h"

namespace rhizodem {

Scene growScene(const Scene& sample, const Scene& grow) {
  const EffectSet root_only = EffectSet()
                                  .with(Effect::Root)
                                  .with(Effect::RootSelfContact)
                                  .with(Effect::RootGravity);
  const EffectSet soil_of_grow(grow.effects.bits() & ~root_only.bits());
  const EffectSet soil_of_sample(sample.effects.bits() & ~root_only.bits());
  if (!(soil_of_grow == soil_of_sample))
    throw ConfigError("effects: the sample was made with [" + soil_of_sample.describe() +
                      "] but the " + sceneKindName(grow.kind) + " scene lists the soil effects [" +
                      soil_of_grow.describe() +
                      "]; list the sample's soil effects plus the root effects");
  Scene s = sample;
  s.kind = grow.kind;
  s.effects = grow.effects;
  s.root = grow.root;
  s.time = grow.time;
  s.neighbor = grow.neighbor;
  s.diagnostics = grow.diagnostics;
  return s;
}

}  // namespace rhizodem

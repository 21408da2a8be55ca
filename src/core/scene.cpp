#include "rhizodem/core/scene.h"

namespace rhizodem {

std::string sceneKindName(SceneKind k) {
  switch (k) {
    case SceneKind::Sediment: return "sediment";
    case SceneKind::Removal: return "removal";
  }
  return "unknown";
}

}  // namespace rhizodem

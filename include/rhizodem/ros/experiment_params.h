// The experiment's scene as soil_sim and root_growth both read it: the scene
// file (~scene) with the launch file's overrides of the root (~kb, ~gap_ratio,
// ~seed_x, ~max_depth), validated by the scene parser like the file itself.
#pragma once

#include <string>

#include "rhizodem/core/scene.h"
#include "rhizodem/io/scene_yaml.h"
#include "rhizodem/ros/params.h"

namespace rhizodem {

struct ExperimentScene {
  std::string path;
  SceneOverrides overrides;
  Scene scene;
};

// ParamError if a parameter is wrong or the scene file does not load (the
// scene parser's message, which names the key, the value and the range).
ExperimentScene readExperimentScene(ParamReader& params);

}  // namespace rhizodem

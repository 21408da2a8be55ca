// Scene files (YAML, read with yaml-cpp) → the typed Scene options.
// Every key is known or an error; every value is range-checked; a parameter
// of an effect the scene does not name is an error (it would silently do
// nothing). Errors are ConfigError naming the key path, the value and what is
// allowed, prefixed by the origin (file name).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rhizodem/core/scene.h"

namespace rhizodem {

// Numbers that replace (or add) keys before the scene is validated, as
// {"section.key", value}: e.g. {"root.kb", 0.1} from a launch argument.
using SceneOverrides = std::vector<std::pair<std::string, double>>;

// Parses YAML text; `origin` names it in error messages (a path or "<string>").
Scene parseScene(const std::string& yaml_text, const std::string& origin,
                 const SceneOverrides& overrides = {});

// Reads and parses a file; a missing/unreadable file is a ConfigError.
Scene loadScene(const std::string& path, const SceneOverrides& overrides = {});

// What a scene key allows, as its errors say it: "root.kb" → "(0, 1000000]"
// (a static range; some keys are also checked against others, e.g.
// particles.r_max against r_min). An unknown key is a ConfigError.
std::string sceneKeyRange(const std::string& path);

// Writes every key of the scene (only the sections that apply to its kind and
// effects) so that parseScene(sceneToYaml(s)) reproduces s exactly
// (doubles printed with 17 significant digits).
std::string sceneToYaml(const Scene& s);

}  // namespace rhizodem

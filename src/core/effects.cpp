#include "rhizodem/core/effects.h"

#include "rhizodem/core/errors.h"

namespace rhizodem {

EffectSet EffectSet::soilDefault() {
  return EffectSet().with(Effect::Elastic).with(Effect::Damping).with(Effect::Friction).with(
      Effect::Gravity);
}

const std::vector<std::pair<std::string, Effect>>& effectTable() {
  static const std::vector<std::pair<std::string, Effect>> table = {
      {"elastic", Effect::Elastic},   {"damping", Effect::Damping},
      {"friction", Effect::Friction}, {"cohesion", Effect::Cohesion},
      {"gravity", Effect::Gravity},   {"root", Effect::Root},
      {"root_self_contact", Effect::RootSelfContact},
      {"root_gravity", Effect::RootGravity},
  };
  return table;
}

std::vector<std::string> EffectSet::names() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : effectTable())
    if (has(e)) out.push_back(name);
  return out;
}

std::string EffectSet::describe() const {
  std::string s;
  for (const auto& n : names()) s += (s.empty() ? "" : "+") + n;
  return s.empty() ? "none" : s;
}

static std::string allowedNames() {
  std::string s;
  for (const auto& [name, e] : effectTable()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

EffectSet parseEffects(const std::vector<std::string>& names, const std::string& key) {
  EffectSet set;
  for (const auto& n : names) {
    bool found = false;
    for (const auto& [name, e] : effectTable()) {
      if (name == n) {
        if (set.has(e)) throw ConfigError(key + ": effect '" + n + "' is listed twice");
        set = set.with(e);
        found = true;
      }
    }
    if (!found)
      throw ConfigError(key + ": unknown effect '" + n + "' (allowed: " + allowedNames() + ")");
  }
  validateEffects(set, key);
  return set;
}

void validateEffects(EffectSet set, const std::string& key) {
  if (!set.has(Effect::Elastic))
    throw ConfigError(key + ": effect 'elastic' is mandatory (the normal contact spring); got [" +
                      set.describe() + "]");
  for (Effect e : {Effect::RootSelfContact, Effect::RootGravity})
    if (set.has(e) && !set.has(Effect::Root))
      throw ConfigError(key + ": effect '" + EffectSet().with(e).names().front() +
                        "' needs effect 'root'; got [" + set.describe() + "]");
}

}  // namespace rhizodem

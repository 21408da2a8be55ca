// The physical effects a scene names. What a scene does not name is not
// simulated: the force stage picks a kernel specialized for the chosen set
// once per run, so a disabled effect has no per-contact cost (docs/MODEL.md §3.7).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rhizodem {

enum class Effect : std::uint32_t {
  Elastic = 1u << 0,   // linear normal spring (mandatory)
  Damping = 1u << 1,   // approach-only viscous normal damping (+ tangential dashpot)
  Friction = 1u << 2,  // elastic-regularized Coulomb friction with history
  Cohesion = 1u << 3,  // constant adhesion between particles
  Gravity = 1u << 4,   // gravity on the particles
  Root = 1u << 5,             // a growing root (or a penetrometer bar)
  RootSelfContact = 1u << 6,  // contacts between non-adjacent root elements
  RootGravity = 1u << 7,      // gravity on the root elements
};

class EffectSet {
 public:
  constexpr EffectSet() = default;
  constexpr explicit EffectSet(std::uint32_t bits) : bits_(bits) {}
  static EffectSet soilDefault();

  bool has(Effect e) const { return (bits_ & static_cast<std::uint32_t>(e)) != 0; }
  EffectSet with(Effect e) const { return EffectSet(bits_ | static_cast<std::uint32_t>(e)); }
  EffectSet without(Effect e) const { return EffectSet(bits_ & ~static_cast<std::uint32_t>(e)); }
  std::uint32_t bits() const { return bits_; }
  bool operator==(const EffectSet& o) const { return bits_ == o.bits_; }

  // Names in a fixed order ("elastic", "damping", ...).
  std::vector<std::string> names() const;
  std::string describe() const;  // "elastic+damping+friction"

 private:
  std::uint32_t bits_ = 0;
};

// All known effect names, in order.
const std::vector<std::pair<std::string, Effect>>& effectTable();

// Parses names into a set; throws ConfigError naming the unknown name and
// listing the allowed ones, and refuses a set without the mandatory effects.
EffectSet parseEffects(const std::vector<std::string>& names, const std::string& key);

// Throws ConfigError if a set is inconsistent (missing mandatory piece).
void validateEffects(EffectSet set, const std::string& key);

}  // namespace rhizodem

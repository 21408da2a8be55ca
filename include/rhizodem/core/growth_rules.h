// The meristem's growth rules (docs/MODEL.md §7.4), apart from the mechanics: how
// fast it elongates, the stiffness of every joint, and the remodeling of the
// rest angles when an element matures. The stepper (Simulation) reports a
// request when the root is planted and whenever the meristem reaches ℓ_g;
// the driver answers it and the stepper applies the answer. The batch run
// answers in-process; the ROS graph answers from the root_growth node — with
// the same numbers, so both give the same run.
#pragma once

#include <cstdint>
#include <vector>

#include "rhizodem/core/scene.h"

namespace rhizodem {

struct GrowthRequest {
  enum class Kind { Start, Mature };
  Kind kind = Kind::Start;
  std::int64_t step = 0;
  std::vector<double> angle;  // axis angle α of bodies 0 (seed) … n (meristem) [rad]
  double mean_diameter = 0;   // soil ⟨d⟩ [m]
  double relaxation_time = 0; // t_g = √(⟨d⟩/g) [s]
};

struct GrowthCommand {
  std::int64_t step = 0;           // the request's step
  double growth_rate = 0;          // u_g [m/s]
  std::vector<double> rest;        // α⁰ of joint k (index 0 unused), one per joint after the command
  std::vector<double> stiffness;   // torsional K of joint k [N·m/rad] (index 0 unused)
};

class GrowthRules {
 public:
  explicit GrowthRules(const RootOptions& o) : opt_(o) {}
  // Start: u_g (root.growth_rate, or ⟨d⟩/(τ/t_g · t_g)) and K_b on the one
  // joint. Mature (n bodies, the meristem at ℓ_g): every existing joint's
  // rest angle becomes its current angle α_{k−1} − α_k and its stiffness
  // K'_b; the new meristem joint gets α⁰ = 0 and K_b.
  GrowthCommand decide(const GrowthRequest& r) const;

 private:
  RootOptions opt_;
};

}  // namespace rhizodem

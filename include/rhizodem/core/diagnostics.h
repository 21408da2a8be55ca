// What a run reports every output interval (and on demand).
#pragma once

#include <cstdint>

namespace rhizodem {

struct Diagnostics {
  std::int64_t step = 0;
  double time = 0;               // step · δt [s]
  double kinetic_energy = 0;     // translation + rotation, per unit thickness [J]
  double mean_speed_ratio = 0;   // ⟨|v|⟩ / √(g⟨d⟩)
  double max_overlap_ratio = 0;  // largest overlap / R_min (particles and walls)
  std::int64_t contacts = 0;     // touching particle pairs
  std::int64_t wall_contacts = 0;
  double coordination = 0;       // (2 pair contacts + wall contacts) / N
  double packing_fraction = 0;   // Φ in the window away from walls and surface
  std::int64_t neighbor_builds = 0;
  std::int64_t dangerous_builds = 0;
  int particles = 0;
};

}  // namespace rhizodem

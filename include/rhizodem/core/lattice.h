// Initial configurations: a triangular lattice of disks with the area-uniform
// size distribution (R² uniform in [R_min², R_max²]), from a seeded RNG.
#pragma once

#include <cstdint>

#include "rhizodem/core/particles.h"
#include "rhizodem/core/scene.h"

namespace rhizodem {

// Deterministic 64-bit generator (splitmix64): the same seed gives the same
// draws on every platform and compiler.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // in [0, 1), 53 random bits
  std::size_t below(std::size_t n);  // in [0, n)
  std::uint64_t state() const { return state_; }  // Rng(state()) goes on with the same draws

 private:
  std::uint64_t state_;
};

struct Lattice {
  Particles particles;
  double box_width = 0;  // columns·a + a/2 (odd rows shifted by a/2)
  double spacing = 0;    // a = 2 R_max (1 + gap)
};

// N disks on the lattice of docs/MODEL.md §9.1 (same layout as shared/anchors/gen_lattice.py).
Lattice triangularLattice(const ParticleOptions& opt);

}  // namespace rhizodem

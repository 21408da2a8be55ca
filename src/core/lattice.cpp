#include "rhizodem/core/lattice.h"

#include <cmath>

namespace rhizodem {

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::size_t Rng::below(std::size_t n) {
  return static_cast<std::size_t>(uniform() * static_cast<double>(n));
}

Lattice triangularLattice(const ParticleOptions& opt) {
  Lattice out;
  Rng rng(opt.seed);
  const double a = 2.0 * opt.r_max * (1.0 + opt.lattice_gap);
  const double dy = a * std::sqrt(3.0) / 2.0;
  out.spacing = a;
  out.box_width = opt.columns * a + a / 2.0;
  out.particles.resize(opt.count);
  for (int k = 0; k < opt.count; ++k) {
    const int row = k / opt.columns, col = k % opt.columns;
    out.particles.x(0, k) = a / 2.0 + col * a + (row % 2 ? a / 2.0 : 0.0);
    out.particles.x(1, k) = a / 2.0 + row * dy;
    const double r2 = opt.r_min * opt.r_min +
                      (opt.r_max * opt.r_max - opt.r_min * opt.r_min) * rng.uniform();
    out.particles.setDisk(k, std::sqrt(r2), opt.density);
  }
  return out;
}

}  // namespace rhizodem

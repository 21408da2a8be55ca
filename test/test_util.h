// Small builders shared by the core tests.
#pragma once

#include <cstdint>
#include <cstring>

#include "rhizodem/core/lattice.h"
#include "rhizodem/core/simulation.h"

namespace rhizodem::test {

// 60 disks released from their triangular lattice under gravity (cohesion
// 1 ⟨m⟩g where the effect is on): they fall, rebuild their lists and pack
// within a few thousand steps.
inline Simulation latticeHeap(EffectSet e) {
  Scene s;
  s.effects = e.with(Effect::Gravity);
  s.contact.cohesion_mg = 1.0;
  s.particles.count = 60;
  s.particles.columns = 6;
  Lattice lat = triangularLattice(s.particles);
  return Simulation(s, lat.particles, lat.box_width);
}

inline Scene sceneWith(EffectSet effects) {
  Scene s;
  s.effects = effects;
  return s;
}

inline EffectSet effects(std::initializer_list<Effect> list) {
  EffectSet e = EffectSet().with(Effect::Elastic);
  for (Effect x : list) e = e.with(x);
  return e;
}

// Particles from (x, y, r) triples, density 2600.
inline Particles disks(std::initializer_list<std::array<double, 3>> list, double density = 2600) {
  Particles p;
  p.resize(list.size());
  std::size_t i = 0;
  for (const auto& d : list) {
    p.x(0, i) = d[0];
    p.x(1, i) = d[1];
    p.setDisk(i, d[2], density);
    ++i;
  }
  return p;
}

// FNV-1a over the bits of the dynamic state.
inline std::uint64_t stateHash(const Particles& p) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto mix = [&h](const double* d, Eigen::Index n) {
    for (Eigen::Index k = 0; k < n; ++k) {
      std::uint64_t b;
      std::memcpy(&b, &d[k], sizeof b);
      for (int s = 0; s < 64; s += 8) h = (h ^ ((b >> s) & 0xff)) * 0x100000001b3ull;
    }
  };
  mix(p.x.data(), p.x.size());
  mix(p.v.data(), p.v.size());
  mix(p.theta.data(), p.theta.size());
  mix(p.omega.data(), p.omega.size());
  return h;
}

}  // namespace rhizodem::test

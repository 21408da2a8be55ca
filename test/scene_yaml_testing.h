// What the scene-file suites share: a Scene compared field by field, the
// repository root and a file's text (test_scene_yaml.cpp, test_shipped_scenes.cpp).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rhizodem/io/scene_yaml.h"

#ifndef RHIZODEM_SOURCE_DIR
#error "RHIZODEM_SOURCE_DIR (the repository root) must be defined by the build"
#endif

namespace rhizodem_test {

inline std::filesystem::path sourceDir() { return std::filesystem::path(RHIZODEM_SOURCE_DIR); }

// A text file's whole contents ("" if it cannot be read).
inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}


inline void expectSameScene(const rhizodem::Scene& a, const rhizodem::Scene& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.effects.bits(), b.effects.bits())
      << a.effects.describe() << " vs " << b.effects.describe();
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.contact.kn, b.contact.kn);
  EXPECT_EQ(a.contact.kt_over_kn, b.contact.kt_over_kn);
  EXPECT_EQ(a.contact.alpha_n, b.contact.alpha_n);
  EXPECT_EQ(a.contact.gamma_t_factor, b.contact.gamma_t_factor);
  EXPECT_EQ(a.contact.mu, b.contact.mu);
  EXPECT_EQ(a.contact.mu_wall, b.contact.mu_wall);
  EXPECT_EQ(a.contact.cohesion_mg, b.contact.cohesion_mg);
  EXPECT_EQ(a.contact.debond_distance, b.contact.debond_distance);
  EXPECT_EQ(a.particles.count, b.particles.count);
  EXPECT_EQ(a.particles.r_min, b.particles.r_min);
  EXPECT_EQ(a.particles.r_max, b.particles.r_max);
  EXPECT_EQ(a.particles.density, b.particles.density);
  EXPECT_EQ(a.particles.seed, b.particles.seed);
  EXPECT_EQ(a.particles.columns, b.particles.columns);
  EXPECT_EQ(a.particles.lattice_gap, b.particles.lattice_gap);
  EXPECT_EQ(a.box.width, b.box.width);
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.safety, b.time.safety);
  EXPECT_EQ(a.time.unsafe, b.time.unsafe);
  EXPECT_EQ(a.neighbor.skin, b.neighbor.skin);
  EXPECT_EQ(a.diagnostics.interval, b.diagnostics.interval);
  EXPECT_EQ(a.diagnostics.max_overlap, b.diagnostics.max_overlap);
  EXPECT_EQ(a.diagnostics.window_margin_d, b.diagnostics.window_margin_d);
  EXPECT_EQ(a.diagnostics.layers, b.diagnostics.layers);
  EXPECT_EQ(a.settle.speed_ratio, b.settle.speed_ratio);
  EXPECT_EQ(a.settle.hold_tg, b.settle.hold_tg);
  EXPECT_EQ(a.settle.max_time, b.settle.max_time);
  EXPECT_EQ(a.settle.check_tg, b.settle.check_tg);
  EXPECT_EQ(a.removal.removals, b.removal.removals);
  EXPECT_EQ(a.removal.pour_mu, b.removal.pour_mu);
  const rhizodem::RootOptions &ra = a.root, &rb = b.root;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {ra.diameter, rb.diameter}, {ra.density, rb.density}, {ra.gap_ratio, rb.gap_ratio},
           {ra.seed_x, rb.seed_x}, {ra.element_length, rb.element_length},
           {ra.tau_over_tg, rb.tau_over_tg}, {ra.growth_rate, rb.growth_rate}, {ra.kb, rb.kb},
           {ra.kb_ratio, rb.kb_ratio}, {ra.ke_over_kn, rb.ke_over_kn},
           {ra.joint_alpha, rb.joint_alpha}, {ra.mu_cap, rb.mu_cap}, {ra.mu_mature, rb.mu_mature},
           {ra.mass_scale, rb.mass_scale}, {ra.max_depth, rb.max_depth},
           {ra.floor_margin_d, rb.floor_margin_d}, {ra.max_time, rb.max_time}})
    EXPECT_EQ(x, y);
  EXPECT_EQ(ra.meristem_mass_follows_length, rb.meristem_mass_follows_length);
  EXPECT_EQ(ra.substeps, rb.substeps);
  EXPECT_EQ(ra.record_interval, rb.record_interval);
}

}  // namespace rhizodem_test

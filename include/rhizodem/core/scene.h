// Scene options: every physical and numerical parameter of a run, with the
// documented defaults of MODEL.md §7. Filled from YAML by rhizodem/io/scene_yaml.h;
// this header is plain data (Box2D's b2WorldDef pattern).
#pragma once

#include <cstdint>
#include <string>

#include "rhizodem/core/effects.h"

namespace rhizodem {

// The granular material and its contact law (MODEL.md §2).
struct ContactOptions {
  double kn = 1e6;             // normal stiffness K_n [N/m]
  double kt_over_kn = 1.0;     // K_t / K_n [-]
  double alpha_n = 0.3;        // normal damping ratio α_n in [0, 1]
  double gamma_t_factor = 1.0; // γ_t = factor · 2 α_n √(m K_t) [-]
  double mu = 0.4;             // particle–particle friction μ [-]
  double mu_wall = 0.4;        // particle–wall friction [-]
  double cohesion_mg = 0.0;    // adhesion f_c in units of ⟨m⟩g [-]
  double debond_distance = 0.0;  // δ_c: adhesion range after separation [m]
};

// Soil particles: size distribution and material (MODEL.md §1).
struct ParticleOptions {
  int count = 1500;           // N
  double r_min = 1e-3;        // [m]
  double r_max = 2e-3;        // [m]
  double density = 2600.0;    // ρ, mass per unit thickness m = ρ π R² [kg/m³]
  std::uint64_t seed = 1;     // RNG seed of the radii draw (and removals)
  int columns = 29;           // lattice sites per row
  double lattice_gap = 0.05;  // lattice spacing = 2 R_max (1 + gap) [-]
};

struct BoxOptions {
  double width = 0.0;  // [m]; 0 = from the lattice: columns·a + a/2
};

struct TimeOptions {
  double dt = 0.0;        // [s]; 0 = safety · stable bound
  double safety = 0.1;    // fraction of the stable bound used when dt = 0
};

struct NeighborOptions {
  double skin = 4e-4;     // Verlet skin [m]
};

struct DiagnosticOptions {
  int interval = 2000;          // steps between diagnostics
  double max_overlap = 0.5;     // stop when an overlap exceeds this · R_min (a stability guard)
  double window_margin_d = 3.0; // Φ window: margin from walls/floor/surface, in ⟨d⟩
  int layers = 8;               // horizontal layers for the homogeneity check
};

// Equilibrium criterion (MODEL.md §3).
struct SettleOptions {
  double speed_ratio = 1e-4;  // mean speed < ratio · √(g⟨d⟩)
  double hold_tg = 3.0;       // ... over this many t_g = √(⟨d⟩/g)
  double max_time = 10.0;     // give up (error) after this simulated time [s]
  double check_tg = 0.05;     // criterion checked every check_tg · t_g
};

// Removal–relaxation protocol (MODEL.md §3).
struct RemovalOptions {
  int removals = 300;        // N*: disks removed one at a time
  double pour_mu = 0.0;      // friction while pouring the dense packing
};

enum class SceneKind { Sediment, Removal };

struct Scene {
  SceneKind kind = SceneKind::Sediment;
  EffectSet effects = EffectSet::soilDefault();
  double gravity = 9.81;  // [m/s²]
  ContactOptions contact;
  ParticleOptions particles;
  BoxOptions box;
  TimeOptions time;
  NeighborOptions neighbor;
  DiagnosticOptions diagnostics;
  SettleOptions settle;
  RemovalOptions removal;
};

std::string sceneKindName(SceneKind k);

}  // namespace rhizodem

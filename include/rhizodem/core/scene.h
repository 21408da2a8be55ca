// Scene options: every physical and numerical parameter of a run, with the
// documented defaults of docs/MODEL.md §12. Filled from YAML by rhizodem/io/scene_yaml.h;
// this header is plain data (Box2D's b2WorldDef pattern).
#pragma once

#include <cstdint>
#include <string>

#include "rhizodem/core/effects.h"

namespace rhizodem {

// The granular material and its contact law (docs/MODEL.md §3).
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

// Soil particles: size distribution and material (docs/MODEL.md §2).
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
  double safety = 0.4;    // fraction of the stable bound used when dt = 0
  int unsafe = 0;         // 1: run a given dt or root.substeps beyond kSafeStepFraction of its bound
  int root_respa = 1;     // 1: root contacts on their own sub-step level; 0: the soil steps at their δt
};

struct NeighborOptions {
  double skin = 4e-4;     // Verlet skin [m]
  // 1: skip the neighbor checks that could find nothing (the drifts since the
  // last one add up to less than every disk's distance to its bound); 0:
  // check every step. The same results either way (docs/MODEL.md §4.3).
  int skip_checks = 1;
};

struct DiagnosticOptions {
  int interval = 2000;          // steps between diagnostics
  double max_overlap = 0.5;     // stop when an overlap exceeds this · R_min (a stability guard)
  double window_margin_d = 3.0; // Φ window: margin from walls/floor/surface, in ⟨d⟩
  int layers = 8;               // horizontal layers for the homogeneity check
  int energy = 0;               // 1: keep the soil's energy budget (energy_ledger.h)
};

// Equilibrium criterion (docs/MODEL.md §9.1).
struct SettleOptions {
  double speed_ratio = 1e-4;  // mean speed < ratio · √(g⟨d⟩)
  double hold_tg = 3.0;       // ... over this many t_g = √(⟨d⟩/g)
  double max_time = 10.0;     // give up (error) after this simulated time [s]
  double check_tg = 0.05;     // criterion checked every check_tg · t_g
};

// Removal–relaxation protocol (docs/MODEL.md §9.3).
struct RemovalOptions {
  int removals = 300;        // N*: disks removed one at a time
  double pour_mu = 0.0;      // friction while pouring the dense packing
};

// The root (docs/MODEL.md §6): a chain of spherolines growing at its tip.
struct RootOptions {
  double diameter = 1e-3;        // d_root = 2 R_r [m]
  double density = 1000.0;       // ρ_r [kg/m³]
  double gap_ratio = 1.54;       // s = d_root / d_gap [-]
  double seed_x = 0.5;           // seed position, fraction of the box width [-]
  double element_length = 1e-3;  // ℓ_g [m]
  double tau_over_tg = 50.0;     // u_g = ⟨d⟩ / (tau_over_tg · t_g) when growth_rate = 0 [-]
  double growth_rate = 0.0;      // u_g [m/s]; 0 = from tau_over_tg
  double kb = 1.0;               // K_b, meristem joint [N·m/rad]
  double kb_ratio = 100.0;       // K'_b / K_b, older joints [-]
  double ke_over_kn = 10.0;      // K_e / K_n, elongational joint spring [-]
  double joint_alpha = 0.3;      // damping ratio of the joint springs [-]
  double mu_cap = 0.0;           // particle–meristem friction [-]
  double mu_mature = 0.4;        // particle–mature element friction [-]
  double mass_scale = 1.0;       // root mass and inertia multiplier (1 = off) [-]
  int meristem_mass_follows_length = 1;  // 1: meristem m, I follow its length; 0: fixed at ℓ_g
  double max_depth = 0.03;       // stop when the tip is this far below the surface [m]
  double floor_margin_d = 3.0;   // ... or within this many ⟨d⟩ of the floor [-]
  double max_time = 0.0;         // give up after this simulated time [s]; 0 = 3 max_depth/u_g
  int substeps = 0;              // joint sub-steps per step; 0 = from the joint stability bound
  int contact_substeps = 0;      // root-contact sub-steps per step (time.root_respa); 0 = automatic
  int record_interval = 1;       // cap-force record every k steps
};

enum class SceneKind { Sediment, Removal, Grow, Penetrometer };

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
  RootOptions root;
};

std::string sceneKindName(SceneKind k);

}  // namespace rhizodem

namespace rhizodem {

// The scene of a root run in a prepared sample: the soil (particles, contact
// law, box, gravity) is the sample's; kind, root, time, neighbor and
// diagnostics options are the grow scene's. The grow scene must list the
// sample's soil effects (ConfigError otherwise) plus its root effects.
Scene growScene(const Scene& sample, const Scene& grow);

}  // namespace rhizodem

# Cohesive sedimentation sample: the reference sample (reference_sample.yaml) with a
# constant particle–particle adhesion f_c = 25 ⟨m⟩g (the study's strongest cohesion,
# docs/MODEL.md §3.5). Everything else is at its default; keys: README.md, "Scene files".
scene: sediment
effects: [elastic, damping, friction, cohesion, gravity]
gravity: 9.81                # acceleration of gravity g [m/s²]

particles:
  count: 1500                # number of disks N [-]
  r_min: 1.0e-3              # smallest radius R_min [m]
  r_max: 2.0e-3              # largest radius R_max [m]
  density: 2600              # ρ; mass per unit thickness m = ρ π R² [kg/m³]
  seed: 1                    # RNG seed of the radii draw [-]
  columns: 29                # lattice sites per row [-]
  lattice_gap: 0.05          # lattice spacing a = 2 R_max (1 + gap) [-]

contact:
  kn: 1.0e6                  # normal stiffness K_n [N/m]
  kt_over_kn: 1.0            # tangential stiffness K_t / K_n [-]
  alpha_n: 0.3               # normal damping ratio α_n [-]
  gamma_t_factor: 1.0        # γ_t = factor · 2 α_n √(m K_t) [-]
  mu: 0.4                    # particle–particle friction coefficient [-]
  mu_wall: 0.4               # particle–wall friction coefficient [-]
  cohesion_mg: 25            # adhesion f_c [⟨m⟩g]
  debond_distance: 0         # adhesion range δ_c after separation [m]

box:
  width: 0                   # inner width [m]; 0 = lattice width columns·a + a/2 (0.1239 m here)

time:
  dt: 0                      # time step [s]; 0 = safety × stable bound
  safety: 0.4                # fraction of the stable bound used when dt = 0 [-]
  unsafe: 0                  # 1: run a given dt above 0.5 × the bound (recorded) [-]

neighbor:
  skin: 4.0e-4               # Verlet-list skin [m]
  skip_checks: 1             # 1: skip the neighbor checks that could find nothing (same results) [-]

diagnostics:
  interval: 2000             # steps between diagnostics [steps]
  max_overlap: 0.5           # stop when an overlap exceeds this × R_min [-]
  window_margin_d: 3.0       # Φ window margin from walls/floor/surface [⟨d⟩]
  layers: 8                  # horizontal layers of the homogeneity check [-]

settle:
  speed_ratio: 1.0e-4        # equilibrium: mean speed < ratio · √(g⟨d⟩) [-]
  hold_tg: 3.0               # ... held for this long [t_g = √(⟨d⟩/g)]
  max_time: 10.0             # give up after this simulated time [s]
  check_tg: 0.05             # criterion checked every check_tg [t_g]

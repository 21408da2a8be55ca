# Benchmark scene: the reference sedimentation material with every effect of the
# like-for-like comparison with LAMMPS (bench/lammps/in.bench2d): linear normal
# spring, approach-only normal damping + tangential dashpot, Coulomb friction
# with history, gravity. Used to settle the beds (automatic δt) and to time
# rhizodem (bench-run --dt 3e-7, the δt of the LAMMPS deck).
# The particles come from the lattice/bed file given to bench-run, so only the
# material keys matter here.
scene: sediment
effects: [elastic, damping, friction, gravity]
gravity: 9.81

particles:
  r_min: 1.0e-3              # [m]
  r_max: 2.0e-3              # [m]
  density: 2600              # ρ; m = ρ π R² per unit thickness [kg/m³]

contact:
  kn: 1.0e6                  # K_n [N/m]
  kt_over_kn: 1.0            # K_t = K_n
  alpha_n: 0.3               # f_d = −2 α_n √(m_eff K_n) δ̇_n (approach only)
  gamma_t_factor: 1.0        # γ_t = factor · 2 α_n √(m_eff K_t)
  mu: 0.4                    # particle–particle friction
  mu_wall: 0.4               # particle–wall friction

time:
  dt: 0                      # automatic (settling); bench-run --dt overrides for timing
  safety: 0.25               # settling δt = 0.25 × stable bound (default 0.4): preparation only

# Settling the benchmark beds (bench-run --settle). A bed whose mean speed stays below
# 1e-3 √(g⟨d⟩) (≈ 1.7e-4 m/s) moves < 1e-6 m over a timed window: at rest for timing.
# The study's 1e-4 takes > 10 s of simulated time at N = 24000 (a slowly damped
# oscillation of the tall bed, period ≈ 0.45 s), i.e. about an hour on one core.
settle:
  speed_ratio: 1.0e-3
  hold_tg: 3.0
  max_time: 30.0

neighbor:
  skin: 4.0e-4               # Verlet skin [m], as LAMMPS's `neighbor 4e-4 bin`

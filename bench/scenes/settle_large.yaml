# Benchmark scene for settling the large beds (N > 6000: bench/run_bench.py
# LARGE_BED): full.yaml with a looser settle criterion and the largest settling δt.
# Same material and contact law as full.yaml, so the timed runs are the same.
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
  safety: 0.5                # settling δt = 0.5 × the stable bound, the largest allowed: preparation only

# Settling the large beds: full.yaml's 1e-3 is reached only once a slowly damped
# oscillation of the tall bed has died out (about 10 min of one idle core at N = 24000,
# more than an hour at N = 96000, which is 1.5 m tall). A mean speed below
# 1e-2 √(g⟨d⟩) (≈ 1.7e-3 m/s) held for 3 t_g moves the bed < 1.3e-6 m over its timed
# window (2500 steps of 3e-7 s at N = 24000, 600 at N = 96000), 300 × less than the
# skin: at rest for timing (bench/README.md).
settle:
  speed_ratio: 1.0e-2
  hold_tg: 3.0
  max_time: 30.0

neighbor:
  skin: 4.0e-4               # Verlet skin [m], as LAMMPS's `neighbor 4e-4 bin`

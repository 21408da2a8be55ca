# Effect-cost benchmark: full.yaml plus a constant particle–particle adhesion
# f_c = 2 ⟨m⟩g (the study's weak cohesion). Timed on the settled bed (rhizodem only).
scene: sediment
effects: [elastic, damping, friction, cohesion, gravity]
gravity: 9.81

particles:
  r_min: 1.0e-3
  r_max: 2.0e-3
  density: 2600

contact:
  kn: 1.0e6
  kt_over_kn: 1.0
  alpha_n: 0.3
  gamma_t_factor: 1.0
  mu: 0.4
  mu_wall: 0.4
  cohesion_mg: 2             # f_c [⟨m⟩g]
  debond_distance: 0         # [m]

time:
  dt: 0

neighbor:
  skin: 4.0e-4

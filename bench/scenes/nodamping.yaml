# Effect-cost benchmark: full.yaml without viscous damping (normal and
# tangential). Timed on the settled bed (rhizodem only).
scene: sediment
effects: [elastic, friction, gravity]
gravity: 9.81

particles:
  r_min: 1.0e-3
  r_max: 2.0e-3
  density: 2600

contact:
  kn: 1.0e6
  kt_over_kn: 1.0
  mu: 0.4
  mu_wall: 0.4

time:
  dt: 0

neighbor:
  skin: 4.0e-4

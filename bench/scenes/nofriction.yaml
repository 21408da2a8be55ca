# Effect-cost benchmark: full.yaml without friction (no tangential spring,
# no tangential dashpot, no torques). Timed on the settled bed (rhizodem only).
scene: sediment
effects: [elastic, damping, gravity]
gravity: 9.81

particles:
  r_min: 1.0e-3
  r_max: 2.0e-3
  density: 2600

contact:
  kn: 1.0e6
  alpha_n: 0.3

time:
  dt: 0

neighbor:
  skin: 4.0e-4

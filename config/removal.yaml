# Removal–relaxation (packing-fraction control, docs/MODEL.md §9.3): 2000 disks of the
# reference material are poured with friction removal.pour_mu = 0 (densest state),
# then friction is set to contact.mu and `removals` randomly chosen bulk disks are
# removed one at a time, relaxing to equilibrium after each; Φ is recorded against
# the number removed. Keys not listed are at their defaults (README.md, "Scene files").
scene: removal
effects: [elastic, damping, friction, gravity]   # removal needs friction
gravity: 9.81                # acceleration of gravity g [m/s²]

particles:
  count: 2000                # number of disks N [-]
  r_min: 1.0e-3              # smallest radius R_min [m]
  r_max: 2.0e-3              # largest radius R_max [m]
  density: 2600              # ρ [kg/m³]
  seed: 1                    # RNG seed of the radii draw and of the removals [-]
  columns: 29                # lattice sites per row [-]

contact:
  mu: 0.4                    # particle–particle friction after pouring [-]
  mu_wall: 0.4               # particle–wall friction [-]

removal:
  removals: 300              # disks removed one at a time, N* [disks]
  pour_mu: 0                 # particle friction while pouring [-]

settle:
  max_time: 30.0             # give up after this simulated time [s]: the frictionless pour of 2000
                             # disks still rattles (mean speed 2.5e-4 sqrt(g<d>)) after the default 10 s

# Small, fast sedimentation scene for tests and demos: 200 disks of the reference
# material on a 10-column lattice (box width 10·a + a/2 = 0.0441 m). Keys not listed
# are at their defaults (README.md, "Scene files").
scene: sediment
effects: [elastic, damping, friction, gravity]

particles:
  count: 200                 # number of disks N [-]
  r_min: 1.0e-3              # smallest radius R_min [m]
  r_max: 2.0e-3              # largest radius R_max [m]
  density: 2600              # ρ [kg/m³]
  seed: 1                    # RNG seed of the radii draw [-]
  columns: 10                # lattice sites per row [-]

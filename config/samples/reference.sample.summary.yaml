particles: 1500
r_min: 0.00100017  # m
r_max: 0.00199881  # m
mean_diameter: 0.00308751  # m
mean_mass: 0.0201174  # kg per unit thickness
box_width: 0.1239  # m
surface_height: 0.11846  # m
effects: [elastic+damping+friction+gravity]
dt: 5.49138e-06  # s (stable bound 5.49138e-05 s)
step: 327240
time: 1.797  # s
relaxation_time_tg: 0.0177407  # s, sqrt(<d>/g)
kinetic_energy: 7.12112e-09  # J
mean_speed_ratio: 9.0931e-05  # <|v|>/sqrt(g<d>)
max_overlap_ratio: 0.0284373  # / R_min
contacts: 2565
wall_contacts: 81
coordination: 3.474
packing_fraction: 0.827184  # window 3 <d> from walls, floor and surface
layer_packing_fractions: [0.833242, 0.838522, 0.821795, 0.823832, 0.827094, 0.821046, 0.833755, 0.818183]  # bottom to top
neighbor_builds: 653
code_version: 0.1.0+88a9e59

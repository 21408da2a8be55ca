particles: 1500
r_min: 0.00100017  # m
r_max: 0.00199881  # m
mean_diameter: 0.00308751  # m
mean_mass: 0.0201174  # kg per unit thickness
box_width: 0.1239  # m
surface_height: 0.117901  # m
effects: [elastic+damping+friction+gravity]
dt: 5.49138e-06  # s (stable bound 5.49138e-05 s)
step: 343116
time: 1.88418  # s
relaxation_time_tg: 0.0177407  # s, sqrt(<d>/g)
kinetic_energy: 5.78486e-09  # J
mean_speed_ratio: 8.95936e-05  # <|v|>/sqrt(g<d>)
max_overlap_ratio: 0.0226532  # / R_min
contacts: 2576
wall_contacts: 84
coordination: 3.49067
packing_fraction: 0.828709  # window 3 <d> from walls, floor and surface
layer_packing_fractions: [0.834237, 0.831615, 0.825189, 0.826536, 0.83527, 0.823973, 0.822782, 0.830067]  # bottom to top
neighbor_builds: 663
code_version: 0.1.0+unknown

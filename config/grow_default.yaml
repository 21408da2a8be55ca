# The default root experiment (docs/MODEL.md §6, §7, §12): a root of diameter 1 mm grows
# down from the top of a prepared sample at u_g = <d>/(50 t_g) until its tip is
# 30 mm deep. The soil (particles, contact law, box) comes from the sample.
scene: grow
effects: [elastic, damping, friction, gravity, root]

root:
  diameter: 1.0e-3         # d_root [m]
  density: 1000            # rho_r [kg/m^3]
  gap_ratio: 1.54          # s = d_root / d_gap [-]
  seed_x: 0.5              # seed position, fraction of the box width [-]
  element_length: 1.0e-3   # l_g [m]
  tau_over_tg: 50          # u_g = <d> / (tau_over_tg t_g) [-]
  growth_rate: 0           # u_g [m/s]; 0 = from tau_over_tg
  kb: 1.0                  # K_b, meristem joint [N m/rad]
  kb_ratio: 100            # K'_b / K_b [-]
  ke_over_kn: 10           # K_e / K_n [-]
  joint_alpha: 0.3         # damping ratio of the joint springs [-]
  mu_cap: 0.0              # particle-meristem friction [-]
  mu_mature: 0.4           # particle-mature element friction [-]
  mass_scale: 1            # root mass/inertia multiplier (1 = off) [-]
  meristem_mass_follows_length: 1   # 1: meristem m, I follow its length [-]
  max_depth: 0.03          # stop at this tip depth below the surface [m]
  floor_margin_d: 3        # ... or this many <d> above the floor [-]
  max_time: 0              # give up after [s]; 0 = 3 max_depth / u_g
  substeps: 0              # joint sub-steps per step; 0 = automatic
  record_interval: 10      # cap-force record every k steps

# A rigid penetrometer: a straight bar of the default root's diameter pushed
# down at the default growth rate through a prepared sample; its mean axial
# force is the hardness H (docs/MODEL.md §10). Soil from the sample.
scene: penetrometer
effects: [elastic, damping, friction, gravity, root]

root:
  diameter: 1.0e-3         # bar diameter [m]
  gap_ratio: 1.54          # s = d_root / d_gap [-]
  seed_x: 0.5              # position, fraction of the box width [-]
  tau_over_tg: 50          # u_g = <d> / (tau_over_tg t_g) [-]
  mu_cap: 0.0              # particle-bar friction [-]
  max_depth: 0.03          # stop at this depth [m]
  record_interval: 10      # force record every k steps

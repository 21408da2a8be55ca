# The penetrometer (config/penetrometer.yaml) for a cohesive sample: effect 'cohesion' listed
# as the sample's effects require (f_c comes from the sample).
scene: penetrometer
effects: [elastic, damping, friction, cohesion, gravity, root]

root:
  diameter: 1.0e-3         # bar diameter [m]
  gap_ratio: 1.54          # s = d_root / d_gap [-]
  seed_x: 0.5              # position, fraction of the box width [-]
  tau_over_tg: 50          # u_g = <d> / (tau_over_tg t_g) [-]
  mu_cap: 0.0              # particle-bar friction [-]
  max_depth: 0.03          # stop at this depth [m]
  record_interval: 10      # force record every k steps

# More seed positions for d16, the soil of small grains whose time.safety 0.3 runs
# docs/TIMESTEP_SOILS.md left open at 25 seeds (44 would tell, if the differences kept their
# mean and spread): the 24 midpoints between config/study/time_safety_soils.yaml's positions
# (0.155 ... 0.845), at both levels: 48 runs, about 1 CPU-hour. Read with it:
#   scripts/rhizodem sweep config/study/time_safety_d16.yaml -o runs/safety_soils_d16
#   scripts/timestep_soils_doc.py runs/safety_soils runs/safety_soils_more runs/safety_soils_d16
sweep: time_safety_d16
scene: config/grow_default.yaml
samples:
  d16: {prepare: config/study/samples/d16.yaml}
set: {root.max_depth: 0.010}
axes:                  # seed first: the runs go seed by seed, both levels of a seed together
  root.seed_x: [0.155, 0.185, 0.215, 0.245, 0.275, 0.305, 0.335, 0.365, 0.395, 0.425, 0.455,
                0.485, 0.515, 0.545, 0.575, 0.605, 0.635, 0.665, 0.695, 0.725, 0.755, 0.785,
                0.815, 0.845]
  time.safety: [0.1, 0.3]

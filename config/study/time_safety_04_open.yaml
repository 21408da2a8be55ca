# More seed positions and samples for the two soils whose time.safety 0.4 runs
# docs/TIMESTEP_SOILS_04.md left open at 25 positions (d42: about 60 would tell; cohesion25:
# about 178): the 72 positions of the 97-seed grid 0.14:0.86:97 that config/study/
# time_safety_soils.yaml did not run, at 0.1 (the reference) and 0.4, in the samples that sweep
# prepared (runs/safety_soils) and, for cohesion25, in two more samples prepared from other
# particle seeds: d42 97 and cohesion25 241 paired positions in all, 576 runs, about 1.1
# CPU-hours and two sedimentations. Sample by sample (d42 first), seed-major, so a sweep stopped
# early leaves whole pairs.
#   scripts/rhizodem sweep config/study/time_safety_04_open.yaml -o runs/safety04_open
# and read with all the sweeps (config/study/time_safety_04_soils.yaml says how).
sweep: time_safety_04_open
scene: config/grow_default.yaml
samples:
  d42: {file: runs/safety_soils/samples/d42.sample}
  cohesion25: {file: runs/safety_soils/samples/cohesion25.sample, scene: config/study/grow_cohesive.yaml}
  cohesion25_p2: {prepare: config/study/samples/cohesion25.yaml, prepare_set: {particles.seed: 2},
                  scene: config/study/grow_cohesive.yaml}
  cohesion25_p3: {prepare: config/study/samples/cohesion25.yaml, prepare_set: {particles.seed: 3},
                  scene: config/study/grow_cohesive.yaml}
set: {root.max_depth: 0.010}
axes:                  # seed first: the runs go seed by seed, both levels of a seed together
  root.seed_x: [0.1475, 0.155, 0.1625, 0.1775, 0.185, 0.1925, 0.2075, 0.215, 0.2225, 0.2375,
                0.245, 0.2525, 0.2675, 0.275, 0.2825, 0.2975, 0.305, 0.3125, 0.3275, 0.335,
                0.3425, 0.3575, 0.365, 0.3725, 0.3875, 0.395, 0.4025, 0.4175, 0.425, 0.4325,
                0.4475, 0.455, 0.4625, 0.4775, 0.485, 0.4925, 0.5075, 0.515, 0.5225, 0.5375,
                0.545, 0.5525, 0.5675, 0.575, 0.5825, 0.5975, 0.605, 0.6125, 0.6275, 0.635,
                0.6425, 0.6575, 0.665, 0.6725, 0.6875, 0.695, 0.7025, 0.7175, 0.725, 0.7325,
                0.7475, 0.755, 0.7625, 0.7775, 0.785, 0.7925, 0.8075, 0.815, 0.8225, 0.8375,
                0.845, 0.8525]
  time.safety: [0.1, 0.4]

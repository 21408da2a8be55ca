# Still more seed positions for d16, which docs/TIMESTEP_SOILS.md left open at 49 (about 80
# would tell, if the differences kept their mean and spread): the 48 quarter points between
# the 49 positions of time_safety_soils.yaml and time_safety_d16.yaml (0.1475 ... 0.8525,
# 0.015 apart), at both levels: 96 runs, about 2 CPU-hours. Every other point comes first, so
# a sweep stopped half way still covers the box evenly; seed-major, so it leaves whole pairs.
#   scripts/rhizodem sweep config/study/time_safety_d16_quarter.yaml -o runs/safety_soils_d16q
#   scripts/timestep_soils_doc.py runs/safety_soils runs/safety_soils_more runs/safety_soils_d16 runs/safety_soils_d16q
sweep: time_safety_d16_quarter
scene: config/grow_default.yaml
samples:
  d16: {prepare: config/study/samples/d16.yaml}
set: {root.max_depth: 0.010}
axes:                  # seed first: the runs go seed by seed, both levels of a seed together
  root.seed_x: [0.1475, 0.1775, 0.2075, 0.2375, 0.2675, 0.2975, 0.3275, 0.3575, 0.3875, 0.4175,
                0.4475, 0.4775, 0.5075, 0.5375, 0.5675, 0.5975, 0.6275, 0.6575, 0.6875, 0.7175,
                0.7475, 0.7775, 0.8075, 0.8375,
                0.1625, 0.1925, 0.2225, 0.2525, 0.2825, 0.3125, 0.3425, 0.3725, 0.4025, 0.4325,
                0.4625, 0.4925, 0.5225, 0.5525, 0.5825, 0.6125, 0.6425, 0.6725, 0.7025, 0.7325,
                0.7625, 0.7925, 0.8225, 0.8525]
  time.safety: [0.1, 0.3]

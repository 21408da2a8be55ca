# More seed positions for d16 at time.safety 0.4, which config/study/time_safety_04_samples.yaml
# left bad by a hair at 49 positions (std -1.78 ± 1.8 <m>g, significant): the 28 quarter points
# of config/study/time_safety_d16_quarter.yaml that have a run at 0.1, so that 0.4 is compared
# on the same 77 positions as 0.3 was (docs/TIMESTEP_SOILS.md); grown in the sample that
# config/study/time_safety_soils.yaml prepared (runs/safety_soils): 28 runs, about 0.25 CPU-hours.
#   scripts/rhizodem sweep config/study/time_safety_04_d16.yaml -o runs/safety04_d16
# and read with all the sweeps (config/study/time_safety_04_soils.yaml says how).
sweep: time_safety_04_d16
scene: config/grow_default.yaml
samples:
  d16: {file: runs/safety_soils/samples/d16.sample}
set: {root.max_depth: 0.010}
axes:                  # seed first, as the sweeps these runs are paired with name their runs
  root.seed_x: [0.1475, 0.1625, 0.1775, 0.1925, 0.2075, 0.2225, 0.2375, 0.2525, 0.2675, 0.2975,
                0.3275, 0.3575, 0.3875, 0.4175, 0.4475, 0.4775, 0.5075, 0.5375, 0.5675, 0.5975,
                0.6275, 0.6575, 0.6875, 0.7175, 0.7475, 0.7775, 0.8075, 0.8375]
  time.safety: [0.4]

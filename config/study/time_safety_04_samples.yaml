# time.safety 0.4 in the three soils of the soil series that needed the most seed positions at
# 0.3 (docs/TIMESTEP_SOILS.md: d16, cohesion2, phi_loose), paired with the time.safety 0.1 and
# 0.3 runs of config/study/time_safety_soils.yaml, _d16.yaml and _samples.yaml: the 0.4 runs
# grow in the very samples those sweeps prepared (run them first, into runs/safety_soils and
# runs/safety_samples), at the 49 positions 0.14 ... 0.86 0.015 W apart that all of these samples
# have at 0.1: d16 1, cohesion2 3, phi_loose 6 samples, 490 runs, about 0.8 CPU-hours. The
# runs go sample by sample; in each, every other point comes first.
# Read with all the sweeps (config/study/time_safety_04_soils.yaml says how).
sweep: time_safety_04_samples
scene: config/grow_default.yaml
samples:
  d16: {file: runs/safety_soils/samples/d16.sample}
  cohesion2: {file: runs/safety_soils/samples/cohesion2.sample, scene: config/study/grow_cohesive.yaml}
  phi_loose: {file: runs/safety_soils/samples/phi_loose.sample}
  cohesion2_p2: {file: runs/safety_samples/samples/cohesion2_p2.sample,
                 scene: config/study/grow_cohesive.yaml}
  phi_loose_p2: {file: runs/safety_samples/samples/phi_loose_p2.sample}
  cohesion2_p3: {file: runs/safety_samples/samples/cohesion2_p3.sample,
                 scene: config/study/grow_cohesive.yaml}
  phi_loose_p3: {file: runs/safety_samples/samples/phi_loose_p3.sample}
  phi_loose_p4: {file: runs/safety_samples/samples/phi_loose_p4.sample}
  phi_loose_p5: {file: runs/safety_samples/samples/phi_loose_p5.sample}
  phi_loose_p6: {file: runs/safety_samples/samples/phi_loose_p6.sample}
set: {root.max_depth: 0.010}
axes:                  # seed first, as the sweeps these runs are paired with name their runs
  root.seed_x: [0.14, 0.17, 0.20, 0.23, 0.26, 0.29, 0.32, 0.35, 0.38, 0.41, 0.44, 0.47, 0.50,
                0.53, 0.56, 0.59, 0.62, 0.65, 0.68, 0.71, 0.74, 0.77, 0.80, 0.83, 0.86,
                0.155, 0.185, 0.215, 0.245, 0.275, 0.305, 0.335, 0.365, 0.395, 0.425, 0.455,
                0.485, 0.515, 0.545, 0.575, 0.605, 0.635, 0.665, 0.695, 0.725, 0.755, 0.785,
                0.815, 0.845]
  time.safety: [0.4]

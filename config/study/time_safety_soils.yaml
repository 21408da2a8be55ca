# time.safety 0.3 against the default 0.1 in the six other soils of the soil series
# (docs/TIMESTEP_SOILS.md; the reference soil is docs/ACCURACY_TIMESTEP.md): the default
# root experiment (s = 1.54, K_b = 1), grown 10 mm deep, at 25 seed positions 0.03 of the
# box width apart, both levels from the same prepared sample: 300 runs.
#   scripts/rhizodem sweep config/study/time_safety_soils.yaml -o runs/safety_soils
#   scripts/timestep_soils_doc.py runs/safety_soils --doc docs/TIMESTEP_SOILS.md --figure docs/figures/timestep_soils.png
sweep: time_safety_soils
scene: config/grow_default.yaml
samples:
  d16: {prepare: config/study/samples/d16.yaml}
  phi_loose: {prepare: config/study/samples/phi_loose.yaml}
  phi_dense: {prepare: config/study/samples/phi_dense.yaml}
  d42: {prepare: config/study/samples/d42.yaml}
  cohesion2: {prepare: config/study/samples/cohesion2.yaml, scene: config/study/grow_cohesive.yaml}
  cohesion25: {prepare: config/study/samples/cohesion25.yaml, scene: config/study/grow_cohesive.yaml}
set: {root.max_depth: 0.010}
axes:
  time.safety: [0.1, 0.3]
  root.seed_x: [0.14, 0.17, 0.20, 0.23, 0.26, 0.29, 0.32, 0.35, 0.38, 0.41, 0.44, 0.47, 0.50,
                0.53, 0.56, 0.59, 0.62, 0.65, 0.68, 0.71, 0.74, 0.77, 0.80, 0.83, 0.86]

# time.safety 0.5, one level beyond the default 0.4, in the six other soils of the soil series
# (docs/TIMESTEP_SOILS_05.md; the reference soil is docs/ACCURACY_TIMESTEP_05.md): the same
# samples and seed positions as config/study/time_safety_04_open.yaml, at 0.5 only, paired
# with the time.safety 0.1 runs of the sweeps named there (run those first). Read with all the
# sweeps:
#   scripts/rhizodem sweep config/study/time_safety_05_soils.yaml -o runs/safety05_soils
#   scripts/rhizodem sweep config/study/time_safety_05_samples.yaml -o runs/safety05_samples
#   scripts/rhizodem sweep config/study/time_safety_05_d16.yaml -o runs/safety05_d16
#   scripts/rhizodem sweep config/study/time_safety_05_open.yaml -o runs/safety05_open
#   scripts/timestep_soils_doc.py runs/safety_soils runs/safety_soils_more runs/safety_soils_d16 \
#     runs/safety_soils_d16q runs/safety_samples runs/safety04_soils runs/safety04_samples \
#     runs/safety04_d16 runs/safety04_open runs/safety05_soils runs/safety05_samples \
#     runs/safety05_d16 runs/safety05_open \
#     --pool cohesion2=cohesion2,cohesion2_p2,cohesion2_p3 \
#     --pool cohesion25=cohesion25,cohesion25_p2,cohesion25_p3 \
#     --pool phi_loose=phi_loose,phi_loose_p2,phi_loose_p3,phi_loose_p4,phi_loose_p5,phi_loose_p6 \
#     --doc docs/TIMESTEP_SOILS_05.md --figure docs/figures/timestep_soils_05.png
sweep: time_safety_05_open
scene: config/grow_default.yaml
samples:
  d42: {file: runs/safety_soils/samples/d42.sample}
  cohesion25: {file: runs/safety_soils/samples/cohesion25.sample, scene: config/study/grow_cohesive.yaml}
  cohesion25_p2: {file: runs/safety04_open/samples/cohesion25_p2.sample,
                  scene: config/study/grow_cohesive.yaml}
  cohesion25_p3: {file: runs/safety04_open/samples/cohesion25_p3.sample,
                  scene: config/study/grow_cohesive.yaml}
set: {root.max_depth: 0.010}
axes:                  # seed first, as the sweeps these runs are paired with name their runs
  root.seed_x: [0.1475, 0.155, 0.1625, 0.1775, 0.185, 0.1925, 0.2075, 0.215, 0.2225, 0.2375,
                0.245, 0.2525, 0.2675, 0.275, 0.2825, 0.2975, 0.305, 0.3125, 0.3275, 0.335,
                0.3425, 0.3575, 0.365, 0.3725, 0.3875, 0.395, 0.4025, 0.4175, 0.425, 0.4325,
                0.4475, 0.455, 0.4625, 0.4775, 0.485, 0.4925, 0.5075, 0.515, 0.5225, 0.5375,
                0.545, 0.5525, 0.5675, 0.575, 0.5825, 0.5975, 0.605, 0.6125, 0.6275, 0.635,
                0.6425, 0.6575, 0.665, 0.6725, 0.6875, 0.695, 0.7025, 0.7175, 0.725, 0.7325,
                0.7475, 0.755, 0.7625, 0.7775, 0.785, 0.7925, 0.8075, 0.815, 0.8225, 0.8375,
                0.845, 0.8525]
  time.safety: [0.5]

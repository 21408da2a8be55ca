# time.safety 0.5, one level beyond the default 0.4, in the six other soils of the soil series
# (docs/TIMESTEP_SOILS_05.md; the reference soil is docs/ACCURACY_TIMESTEP_05.md): the same
# samples and seed positions as config/study/time_safety_04_samples.yaml, at 0.5 only, paired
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
sweep: time_safety_05_samples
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
  time.safety: [0.5]

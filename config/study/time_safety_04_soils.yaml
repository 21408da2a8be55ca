# time.safety 0.4 in the six other soils of the soil series (docs/TIMESTEP_SOILS_04.md; the
# reference soil is docs/ACCURACY_TIMESTEP_04.md), paired with the time.safety 0.1 and 0.3 runs
# of config/study/time_safety_soils.yaml: the 0.4 runs grow in the very samples that sweep
# prepared (run it first, into runs/safety_soils), at its 25 seed positions. This file: the
# three soils left at 25 positions (cohesion25, d42, phi_dense), 75 runs, about 4 CPU-minutes;
# config/study/time_safety_04_samples.yaml has the other three, time_safety_04_d16.yaml and
# time_safety_04_open.yaml more positions and samples where these left 0.4 undecided. Read with
# all the sweeps:
#   scripts/rhizodem sweep config/study/time_safety_04_soils.yaml -o runs/safety04_soils
#   scripts/rhizodem sweep config/study/time_safety_04_samples.yaml -o runs/safety04_samples
#   scripts/rhizodem sweep config/study/time_safety_04_d16.yaml -o runs/safety04_d16
#   scripts/rhizodem sweep config/study/time_safety_04_open.yaml -o runs/safety04_open
#   scripts/timestep_soils_doc.py runs/safety_soils runs/safety_soils_more runs/safety_soils_d16 \
#     runs/safety_soils_d16q runs/safety_samples runs/safety04_soils runs/safety04_samples \
#     runs/safety04_d16 runs/safety04_open \
#     --pool cohesion2=cohesion2,cohesion2_p2,cohesion2_p3 \
#     --pool cohesion25=cohesion25,cohesion25_p2,cohesion25_p3 \
#     --pool phi_loose=phi_loose,phi_loose_p2,phi_loose_p3,phi_loose_p4,phi_loose_p5,phi_loose_p6 \
#     --doc docs/TIMESTEP_SOILS_04.md --figure docs/figures/timestep_soils_04.png
sweep: time_safety_04_soils
scene: config/grow_default.yaml
samples:
  cohesion25: {file: runs/safety_soils/samples/cohesion25.sample, scene: config/study/grow_cohesive.yaml}
  d42: {file: runs/safety_soils/samples/d42.sample}
  phi_dense: {file: runs/safety_soils/samples/phi_dense.sample}
set: {root.max_depth: 0.010}
axes:                  # seed first, as the sweeps these runs are paired with name their runs
  root.seed_x: [0.14, 0.17, 0.20, 0.23, 0.26, 0.29, 0.32, 0.35, 0.38, 0.41, 0.44, 0.47, 0.50,
                0.53, 0.56, 0.59, 0.62, 0.65, 0.68, 0.71, 0.74, 0.77, 0.80, 0.83, 0.86]
  time.safety: [0.4]

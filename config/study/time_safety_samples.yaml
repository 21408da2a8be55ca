# time.safety 0.3 against 0.1 in more samples of the two soils docs/TIMESTEP_SOILS.md left
# open at 97 seed positions of one sample: cohesion2 (about 130 would tell) and phi_loose
# (about 210). Each new sample is the soil's scene prepared from another particle seed (the
# radii draw, and for phi_loose the removals), an independent draw of the same soil; 49 seed
# positions 0.015 W apart in each, both levels: 686 runs, about 1.7 CPU-hours, and five
# removal-relaxations of about 6 min. The samples alternate between the soils, seed-major, so
# a sweep stopped early leaves whole pairs of both; phi_loose_p5 and _p6 came last, when the
# first five samples' runs showed phi_loose still open at 102 positions (about 290 would tell).
# Read with the other sweeps, each soil's samples as one:
#   scripts/rhizodem sweep config/study/time_safety_samples.yaml -o runs/safety_samples
#   scripts/timestep_soils_doc.py runs/safety_soils runs/safety_soils_more runs/safety_soils_d16 \
#     runs/safety_soils_d16q runs/safety_samples \
#     --pool cohesion2=cohesion2,cohesion2_p2,cohesion2_p3 \
#     --pool phi_loose=phi_loose,phi_loose_p2,phi_loose_p3,phi_loose_p4,phi_loose_p5,phi_loose_p6
sweep: time_safety_samples
scene: config/grow_default.yaml
samples:
  cohesion2_p2: {prepare: config/study/samples/cohesion2.yaml, prepare_set: {particles.seed: 2},
                 scene: config/study/grow_cohesive.yaml}
  phi_loose_p2: {prepare: config/study/samples/phi_loose.yaml, prepare_set: {particles.seed: 2}}
  cohesion2_p3: {prepare: config/study/samples/cohesion2.yaml, prepare_set: {particles.seed: 3},
                 scene: config/study/grow_cohesive.yaml}
  phi_loose_p3: {prepare: config/study/samples/phi_loose.yaml, prepare_set: {particles.seed: 3}}
  phi_loose_p4: {prepare: config/study/samples/phi_loose.yaml, prepare_set: {particles.seed: 4}}
  phi_loose_p5: {prepare: config/study/samples/phi_loose.yaml, prepare_set: {particles.seed: 5}}
  phi_loose_p6: {prepare: config/study/samples/phi_loose.yaml, prepare_set: {particles.seed: 6}}
set: {root.max_depth: 0.010}
axes:                  # seed first: the runs go seed by seed, both levels of a seed together
  root.seed_x: [0.14, 0.155, 0.17, 0.185, 0.20, 0.215, 0.23, 0.245, 0.26, 0.275, 0.29, 0.305,
                0.32, 0.335, 0.35, 0.365, 0.38, 0.395, 0.41, 0.425, 0.44, 0.455, 0.47, 0.485,
                0.50, 0.515, 0.53, 0.545, 0.56, 0.575, 0.59, 0.605, 0.62, 0.635, 0.65, 0.665,
                0.68, 0.695, 0.71, 0.725, 0.74, 0.755, 0.77, 0.785, 0.80, 0.815, 0.83, 0.845,
                0.86]
  time.safety: [0.1, 0.3]

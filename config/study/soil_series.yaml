# Experiment 3 of docs/STUDY.md (docs/MODEL.md §9, §10, §11.2): <F>(K_b) and the hardness H in a series
# of soils, then the collapse <F>/H against K_b/(H<d>) across all of them. As run on a
# 2-core machine: 4 K_b x 3 seed positions + 3 penetrometer runs per sample, grown 10 mm
# deep, s = 0.86 (1.54 for d16, whose gap must exceed its smallest grains), 7 soils plus
# the reference soil at s = 1.54 and at l_g = 0.5 and 2 mm: 150 runs. The full series
# for a cluster — 5 seeds, 6 K_b, 30 mm — is config/study/soil_series_full.yaml.
#   reference   the bundled sedimentation sample (Phi 0.827, <d> 3.1 mm)
#   d16         <d> = 1.6 mm, R_max/R_min = 2.5, 5574 disks (same total disk area), s = 1.54
#   phi_loose   removal-relaxation, N* = 120 removals (the loose end of the Phi series)
#   phi_dense   removal-relaxation, N* = 0 (poured with mu = 0: the densest packing)
#   d42         <d> = 4.2 mm, R_max/R_min = 5, 776 disks (same total disk area)
#   cohesion2   f_c = 2 <m>g;  cohesion25: f_c = 25 <m>g
#   s154        the reference sample, s = 1.54;  lg05, lg20: element length l_g = 0.5, 2 mm
sweep: soil_series
scene: config/grow_default.yaml
samples:                      # in the order they run: the most telling first
  reference: config/samples/reference.sample
  d16: {prepare: config/study/samples/d16.yaml, set: {root.gap_ratio: 1.54}}
  phi_loose: {prepare: config/study/samples/phi_loose.yaml}
  cohesion25: {prepare: config/study/samples/cohesion25.yaml, scene: config/study/grow_cohesive.yaml,
               penetrometer_scene: config/study/penetrometer_cohesive.yaml}
  d42: {prepare: config/study/samples/d42.yaml}
  phi_dense: {prepare: config/study/samples/phi_dense.yaml}
  cohesion2: {prepare: config/study/samples/cohesion2.yaml, scene: config/study/grow_cohesive.yaml,
              penetrometer_scene: config/study/penetrometer_cohesive.yaml}
  s154: {file: config/samples/reference.sample, set: {root.gap_ratio: 1.54}}
  lg05: {file: config/samples/reference.sample, set: {root.element_length: 5.0e-4}}
  lg20: {file: config/samples/reference.sample, set: {root.element_length: 2.0e-3}}
set: {root.gap_ratio: 0.86, root.max_depth: 0.010}
axes:
  root.kb: [0.01, 0.1, 1, 10]
  root.seed_x: [0.3, 0.5, 0.7]
penetrometer:                # the top-level and per-sample sets apply to it too
  scene: config/penetrometer.yaml
  axes: {root.seed_x: [0.3, 0.5, 0.7]}

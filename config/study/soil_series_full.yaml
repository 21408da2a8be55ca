# Experiment 3 of docs/STUDY.md at full size, for a cluster: <F>(K_b) and H in every soil
# of the series, 5 seed positions, 6 K_b from very soft to stiff, grown 30 mm deep (the
# default depth), then the collapse across all samples. `--dry-run` prints its core-hours
# (docs/STUDY.md quotes them); run it with
#   scripts/rhizodem sweep config/study/soil_series_full.yaml -o runs/soil_full --engine slurm
# Samples (docs/MODEL.md §2, §9): three packing fractions (removal-relaxation N* = 0 and 120, and
# the sedimentation sample), three mean diameters at the same total disk area (1.6 mm:
# 5574 disks; 3.1 mm: the reference; 4.2 mm: 776 disks), cohesion f_c = 0, 2, 25 <m>g,
# s = 0.86 and 1.54, l_g = 0.5, 1, 2 mm. The 1 mm root fits the 1.6 mm sample's smallest
# grains (R_min = 0.43 mm) only when d_gap/2 < R_min, i.e. s > 1.16: d16 runs at s = 1.54.
sweep: soil_series_full
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
  phi_dense: {prepare: config/study/samples/phi_dense.yaml}
  phi_loose: {prepare: config/study/samples/phi_loose.yaml}
  d16: {prepare: config/study/samples/d16.yaml, set: {root.gap_ratio: 1.54}}
  d42: {prepare: config/study/samples/d42.yaml}
  cohesion2: {prepare: config/study/samples/cohesion2.yaml, scene: config/study/grow_cohesive.yaml,
              penetrometer_scene: config/study/penetrometer_cohesive.yaml}
  cohesion25: {prepare: config/study/samples/cohesion25.yaml, scene: config/study/grow_cohesive.yaml,
               penetrometer_scene: config/study/penetrometer_cohesive.yaml}
  s154: {file: config/samples/reference.sample, set: {root.gap_ratio: 1.54}}
  lg05: {file: config/samples/reference.sample, set: {root.element_length: 5.0e-4}}
  lg20: {file: config/samples/reference.sample, set: {root.element_length: 2.0e-3}}
set: {root.gap_ratio: 0.86, root.max_depth: 0.030}
axes:
  root.kb: [0.01, 0.1, 0.55, 2, 6, 50]
  root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]
penetrometer:                # the top-level and per-sample sets apply to it too
  scene: config/penetrometer.yaml
  axes: {root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]}

# Experiment 2 of docs/STUDY.md (docs/MODEL.md §11.2): <F>(K_b) at s = 0.86 from a very soft
# root to a rigid one, 5 seed positions per K_b, and the penetrometer's hardness H in
# the same sample (5 seed positions): 35 runs. Grown 15 mm deep (half the default run's 30 mm,
# chosen when the default time step was 4 times smaller; 30 mm deep, these 35 runs are the
# reference sample's in the full soil series, config/study/soil_series_full.yaml: 0.12
# core-hours on the 2-core AMD EPYC of docs/STUDY.md).
#   scripts/rhizodem sweep config/study/kb_s086.yaml -o runs/kb --engine slurm
#   scripts/rhizodem analyze runs/kb
sweep: kb_s086
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
set: {root.gap_ratio: 0.86, root.max_depth: 0.015}
axes:
  root.kb: [0.01, 0.1, 0.55, 2, 6, 50]
  root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]
penetrometer:
  scene: config/penetrometer.yaml
  set: {root.gap_ratio: 0.86, root.max_depth: 0.015}
  axes: {root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]}

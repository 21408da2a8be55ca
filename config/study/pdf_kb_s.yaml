# Experiment 1 of docs/STUDY.md (docs/MODEL.md §11.1): the cap-force signal and its pdf for
# K_b from 0.55 to 6 N m at s = 0.86 and s = 1.54, 5 seed positions each (20 runs),
# grown 15 mm deep (half the default depth: chosen when the default time step was 4 times
# smaller). The same groups 30 mm deep are in the full soil series
# (config/study/soil_series_full.yaml: its reference and s154 samples, docs/STUDY.md).
sweep: pdf_kb_s
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
set: {root.max_depth: 0.015}
axes:
  root.kb: [0.55, 6]
  root.gap_ratio: [0.86, 1.54]
  root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]

# Experiment 2 of docs/STUDY.md (config/study/kb_s086.yaml) with the root's contacts on the
# soil's step (time.root_respa 0, every disk at the meristem's δt): the <F>(K_b) curve under
# each time-step scheme, side by side in docs/TIME_POLICY.md. 35 runs, 15 mm deep.
#   scripts/rhizodem sweep config/study/kb_s086_respa0.yaml -o runs/kb_respa0 --engine parallel
#   scripts/rhizodem analyze runs/kb_respa0
sweep: kb_s086_respa0
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
set: {root.gap_ratio: 0.86, root.max_depth: 0.015, time.root_respa: 0}
axes:
  root.kb: [0.01, 0.1, 0.55, 2, 6, 50]
  root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]
penetrometer:
  scene: config/penetrometer.yaml
  set: {root.gap_ratio: 0.86, root.max_depth: 0.015, time.root_respa: 0}
  axes: {root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]}

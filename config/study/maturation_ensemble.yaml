# Moving the maturation of an element to the start of the next step (docs/MODEL.md §7.3)
# changed results from the first maturation on; this ensemble shows the change is within the
# spread of the chaotic process: the default root grown 10 mm deep at 16 seed positions, run once
# with the build before the change and once with the build after it (RHIZODEM_CLI names the
# build), then compared by
#   scripts/ensemble_diff.py runs/maturation_before runs/maturation_after
sweep: maturation_ensemble
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
set: {root.max_depth: 0.010}
axes:
  root.seed_x: [0.2, 0.24, 0.28, 0.32, 0.36, 0.4, 0.44, 0.48, 0.52, 0.56, 0.6, 0.64, 0.68, 0.72, 0.76, 0.8]

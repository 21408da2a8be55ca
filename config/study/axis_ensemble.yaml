# Turning the root bodies' axes in the joints' sub-steps instead of taking cos and sin of every
# angle in every sub-step (docs/MODEL.md §6.6) changed results in their last bits; this ensemble
# shows the change is within the spread of the chaotic process: the default root grown 10 mm
# deep at 16 seed positions, run once with the build before the change and once with the build
# after it (RHIZODEM_CLI names the build), then compared by
#   scripts/ensemble_diff.py runs/axis_before runs/axis_after
sweep: axis_ensemble
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
set: {root.max_depth: 0.010}
axes:
  root.seed_x: [0.2, 0.24, 0.28, 0.32, 0.36, 0.4, 0.44, 0.48, 0.52, 0.56, 0.6, 0.64, 0.68, 0.72, 0.76, 0.8]

# The Eigen-ABI fix (README, "Using the core from another program") changed results in their
# last bits; this ensemble shows the change is within the spread of the chaotic process: the
# default root grown 10 mm deep at 8 seed positions, run once with the build before the fix
# and once with the build after it (RHIZODEM_CLI names the build), then compared by
#   scripts/ensemble_diff.py runs/abi_before runs/abi_after
sweep: abi_ensemble
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
set: {root.max_depth: 0.010}
axes:
  root.seed_x: [0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65]

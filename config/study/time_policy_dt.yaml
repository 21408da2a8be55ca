# The third arm of the time-step policy comparison (docs/TIME_POLICY.md): the root on the
# soil's step (time.root_respa 0) at the sub-stepped run's δt, 5.49138e-6 s (the soil's
# bound x time.safety 0.1; the root contacts' bound allows up to 1.0e-5 s), so that the
# effect of the soil's δt and that of sub-stepping the root can be told apart. 10 runs.
#   scripts/rhizodem sweep config/study/time_policy_dt.yaml -o runs/time_policy_dt --engine parallel
sweep: time_policy_dt
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
set: {time.root_respa: 0, time.dt: 5.49138e-06}
axes:
  root.seed_x: [0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7]

# The time-step policy on the default run (docs/TIME_POLICY.md, issue #10): the root's
# contacts on the soil's step (time.root_respa 0, every disk at the meristem's δt) or
# on their own sub-step levels (1, the default), 10 seed positions each, the default
# run's 30 mm depth: 20 runs. The speed-up is the ratio of the runs' CPU seconds, the
# accuracy cost the difference of the ensembles' <F> with its confidence interval.
#   scripts/rhizodem sweep config/study/time_policy.yaml -o runs/time_policy --engine parallel
#   scripts/rhizodem analyze runs/time_policy
sweep: time_policy
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
axes:
  time.root_respa: [0, 1]
  root.seed_x: [0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7]

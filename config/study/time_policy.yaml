# The time-step policy on the default run (docs/ACCURACY.md, issue #10): the root's
# contacts on the soil's step (time.root_respa 0, every disk at the meristem's δt) or
# on the joints' sub-step level (1, the default), 5 seed positions each, the default
# run's 30 mm depth: 10 runs. The speed-up is the ratio of the runs' CPU seconds, the
# accuracy cost the difference of the ensembles' <F> with its confidence interval.
#   scripts/rhizodem sweep config/study/time_policy.yaml -o runs/time_policy --engine parallel
#   scripts/rhizodem analyze runs/time_policy
sweep: time_policy
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
axes:
  time.root_respa: [0, 1]
  root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]

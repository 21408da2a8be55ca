# A small example sweep (for tests and demos, a few seconds per run): the 200-disk
# sample, prepared once into DIR/samples/small.sample, two K_b and two seed positions,
# grown 2.5 mm deep; one penetrometer run. Run it with
#   scripts/rhizodem sweep config/study/example_small.yaml -o runs/example_small
sweep: example_small
scene: config/grow_default.yaml
samples:
  small: {prepare: config/small_sample.yaml}
set: {root.max_depth: 0.0025}
axes:
  root.kb: [0.55, 3]
  root.seed_x: [0.4, 0.6]
penetrometer:
  scene: config/penetrometer.yaml
  axes: {root.seed_x: [0.5]}

# time.safety 0.5, one level beyond the default 0.4, in the six other soils of the soil series
# (docs/TIMESTEP_SOILS_05.md; the reference soil is docs/ACCURACY_TIMESTEP_05.md): the same
# samples and seed positions as config/study/time_safety_04_d16.yaml, at 0.5 only, paired
# with the time.safety 0.1 runs of the sweeps named there (run those first). Read with all the
# sweeps:
#   scripts/rhizodem sweep config/study/time_safety_05_soils.yaml -o runs/safety05_soils
#   scripts/rhizodem sweep config/study/time_safety_05_samples.yaml -o runs/safety05_samples
#   scripts/rhizodem sweep config/study/time_safety_05_d16.yaml -o runs/safety05_d16
#   scripts/rhizodem sweep config/study/time_safety_05_open.yaml -o runs/safety05_open
#   scripts/timestep_soils_doc.py runs/safety_soils runs/safety_soils_more runs/safety_soils_d16 \
#     runs/safety_soils_d16q runs/safety_samples runs/safety04_soils runs/safety04_samples \
#     runs/safety04_d16 runs/safety04_open runs/safety05_soils runs/safety05_samples \
#     runs/safety05_d16 runs/safety05_open \
#     --pool cohesion2=cohesion2,cohesion2_p2,cohesion2_p3 \
#     --pool cohesion25=cohesion25,cohesion25_p2,cohesion25_p3 \
#     --pool phi_loose=phi_loose,phi_loose_p2,phi_loose_p3,phi_loose_p4,phi_loose_p5,phi_loose_p6 \
#     --doc docs/TIMESTEP_SOILS_05.md --figure docs/figures/timestep_soils_05.png
sweep: time_safety_05_d16
scene: config/grow_default.yaml
samples:
  d16: {file: runs/safety_soils/samples/d16.sample}
set: {root.max_depth: 0.010}
axes:                  # seed first, as the sweeps these runs are paired with name their runs
  root.seed_x: [0.1475, 0.1625, 0.1775, 0.1925, 0.2075, 0.2225, 0.2375, 0.2525, 0.2675, 0.2975,
                0.3275, 0.3575, 0.3875, 0.4175, 0.4475, 0.4775, 0.5075, 0.5375, 0.5675, 0.5975,
                0.6275, 0.6575, 0.6875, 0.7175, 0.7475, 0.7775, 0.8075, 0.8375]
  time.safety: [0.5]

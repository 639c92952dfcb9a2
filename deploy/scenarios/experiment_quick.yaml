# Experiments: the quick matrix that CI runs end to end (tests/experiments): a small
# procedural room-sized warehouse, two robots, a few simulated seconds. Checks the pipeline
# (every file produced, numbers sane), not the science.
name: experiment_quick
description: Quick experiment matrix - small procedural warehouse, 2 robots
duration_s: 8.0
team:
  robots: 2
world:
  kind: procedural
  procedural:
    seed: 1
    size_m: [14.0, 10.0, 4.0]
    shelf_height_m: 2.5
    shelf_levels: 2
    row_segment_length_m: 6.0
    clutter_count: 4
    offices: false
    mezzanine: false
sim:
  start_seed: 101
  start_sampler:
    height_above_floor_m: 1.0
    min_separation_m: 1.5
    border_m: 1.0
planning:
  geofence_min_m: [-7.0, -5.0, 0.0]
  geofence_max_m: [7.0, 5.0, 4.0]
clock:
  mode: lockstep
  max_real_time_factor: 0.0
launch:
  grace_s: 10.0
experiment:
  config: E1
monitor:
  config_name: E1

# Experiments (docs/experiments.md): the procedural large warehouse, 60 x 40 x 10 m
# (shelf rows, clutter, offices and a mezzanine at the +x end, no roof), three robots. The
# configuration is one key, experiment.config: E1 | E2 | E3 | E4; start poses are sampled near
# the floor from sim.start_seed (the runner sets one per trial, the same in every configuration).
name: experiment_large_warehouse
description: Experiment matrix world - procedural 60 x 40 x 10 m warehouse, 3 robots
duration_s: 900.0
team:
  robots: 3
world:
  kind: procedural
  procedural:
    seed: 8
    size_m: [60.0, 40.0, 10.0]
    shelf_height_m: 5.0
    shelf_levels: 4
    row_segment_length_m: 20.0
    clutter_count: 40
    offices: true
    mezzanine: true
sim:
  start_seed: 101
  start_sampler:
    height_above_floor_m: 1.0
    min_separation_m: 2.0
    border_m: 2.0
planning:
  # No roof: cells outside the building count as obstacles.
  geofence_min_m: [-30.0, -20.0, 0.0]
  geofence_max_m: [30.0, 20.0, 10.0]
clock:
  mode: lockstep
  max_real_time_factor: 0.0
experiment:
  config: E1
  full_data:
    global:
      bounds_min_m: [-32.0, -22.0, -1.0]
      bounds_max_m: [32.0, 22.0, 12.0]
monitor:
  config_name: E1

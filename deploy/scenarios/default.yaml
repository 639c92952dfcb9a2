# The default scenario: three robots explore a small procedural warehouse (24 x 16 x 5 m:
# shelf rows, clutter, a mezzanine at the +x end, no roof) in lockstep, with the live monitor.
# Every key has a working default; see docs/usage.md for the full list. Larger worlds are
# scenario files of their own (large_warehouse.yaml, aws_warehouse.yaml).
name: default
description: Three robots explore a small procedural warehouse, with the live monitor
duration_s: 300.0   # an upper bound: the run ends when every robot reports nothing left to explore (measured: 195 s)
team:
  robots: 3
clock:
  mode: lockstep
  tick_period_s: 0.1
  max_real_time_factor: 4.0
  ack_timeout_s: 10.0
world:
  kind: procedural
  procedural:
    seed: 1
    size_m: [24.0, 16.0, 5.0]
    shelf_height_m: 3.0
    shelf_levels: 3
    row_segment_length_m: 12.0
    clutter_count: 12
    offices: false
    mezzanine: true
    end_zone_depth_m: 5.0
    office_height_m: 2.5
planning:
  # The region to explore: cells outside count as obstacles (the warehouse has no roof).
  geofence_min_m: [-12.0, -8.0, 0.0]
  geofence_max_m: [12.0, 8.0, 5.0]
dds:
  sim_domain: 10
  team_domain: 11
  team:
    bandwidth_bytes_per_s: 0
robot:
  telemetry_period_s: 1.0
monitor:
  print_period_s: 1.0

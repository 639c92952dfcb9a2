# The room of tests/robot_agent/planning/test_solo_exploration.cpp, for the solo_explore bench:
#   solo_explore --scenario tests/benchmarks/planning/solo_room.yaml -q [--set mapping.mc.surface_core_sigma=0]
name: solo_room
world:
  kind: procedural
  procedural:
    size_m: [10.0, 10.0, 3.2]
    shelf_height_m: 2.0
    shelf_levels: 2
    row_segment_length_m: 4.0
    clutter_count: 4
    offices: false
    mezzanine: false
    office_height_m: 2.4
sim:
  start_poses:
    - [3.61, 0.75, 1.0, 0.0]
planning:
  geofence_min_m: [-5.0, -5.0, 0.0]
  geofence_max_m: [5.0, 5.0, 3.2]
duration_s: 120.0

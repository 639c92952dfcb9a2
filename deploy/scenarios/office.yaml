# A procedural office floor, 40 x 30 m under a 2.7 m ceiling (a closed building): an entrance
# hall at the -x end, two corridors joined by a cross corridor, 34 furnished rooms with doors of
# 0.9-1.2 m (docs/worlds.md). Three robots start in the hall (sampled from sim.start_seed inside
# the world's start region); configuration E1 as in experiment_large_warehouse.yaml.
name: office
description: Procedural 40 x 30 m office floor (34 rooms, ceiling 2.7 m), 3 robots starting in the hall
duration_s: 900.0
team:
  robots: 3
world:
  kind: office
  office:
    seed: 3
sim:
  start_seed: 101
  start_sampler:
    height_above_floor_m: 1.0
    min_separation_m: 2.0
planning:
  # The world's box, slabs included.
  geofence_min_m: [-20.0, -15.0, -0.2]
  geofence_max_m: [20.0, 15.0, 2.9]
clock:
  mode: lockstep
  max_real_time_factor: 0.0
experiment:
  config: E1
  full_data:
    global:
      bounds_min_m: [-22.0, -17.0, -1.0]
      bounds_max_m: [22.0, 17.0, 4.0]
monitor:
  config_name: E1

# A procedural mine: 1.16 km of tunnels 2.4-3.6 m wide and 2.8-3.7 m tall on a 7 x 7 grid of
# junctions 16 m apart (loops, dead ends, ramps up to 15 degrees), three chambers, four tunnels
# whose ceiling opens into a stope rising 10.5 m above their floor (beyond the camera's range);
# 104 x 102 x 10.9 m, 133 k triangles (docs/worlds.md). Three
# robots start in the start chamber (sampled from sim.start_seed inside the world's start
# region); configuration E1 as in experiment_large_warehouse.yaml.
name: tunnels
description: Procedural mine, 1.1 km of tunnels with junctions, loops, ramps and chambers, 3 robots from the start chamber
duration_s: 1800.0
team:
  robots: 3
world:
  kind: tunnels
  tunnels:
    seed: 1
sim:
  start_seed: 101
  start_sampler:
    height_above_floor_m: 1.0
    min_separation_m: 2.0
planning:
  # The world's box (rock outside the tunnels holds no triangles; the fence keeps plans inside the box).
  geofence_min_m: [-52.2, -50.3, 0.0]
  geofence_max_m: [52.0, 52.3, 10.9]
clock:
  mode: lockstep
  max_real_time_factor: 0.0
experiment:
  config: E1
  full_data:
    global:
      bounds_min_m: [-54.0, -52.0, -1.0]
      bounds_max_m: [54.0, 54.0, 11.0]
monitor:
  config_name: E1

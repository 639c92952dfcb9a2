# Clearpath's office (cpr_office_gazebo, one Collada mesh): 44 x 25 m, walls 2.5 m tall, no
# ceiling, window openings in the outer walls. The geofence stops 0.1 m below the walls' tops,
# so the rooms are reached through their doors only. Three robots start in the open room west
# of the central block, clear of the furniture; configuration E1 as in
# experiment_large_warehouse.yaml.
name: cpr_office
description: Clearpath office mesh (44 x 25 m, no ceiling), 3 robots
duration_s: 600.0
team:
  robots: 3
world:
  kind: mesh
  path: ${MURMUR_SHARED_DATA}/worlds/cpr_office/cpr_office_gazebo/meshes/office.dae
sim:
  # Starts sampled from sim.start_seed inside the building's central open area (the mesh's box
  # also holds the outdoors, so the world gives no start region of its own).
  start_seed: 101
  start_sampler:
    region_min_m: [-3.0, 0.5, 0.0]
    region_max_m: [2.0, 4.5, 2.4]
    height_above_floor_m: 1.0
    min_separation_m: 1.5
planning:
  # The mesh's box, topped below the walls (2.51 m).
  geofence_min_m: [-15.0, -12.2, 0.0]
  geofence_max_m: [29.0, 13.3, 2.4]
clock:
  mode: lockstep
  max_real_time_factor: 0.0
experiment:
  config: E1
  full_data:
    global:
      bounds_min_m: [-17.0, -14.0, -1.0]
      bounds_max_m: [31.0, 15.0, 4.0]
monitor:
  config_name: E1

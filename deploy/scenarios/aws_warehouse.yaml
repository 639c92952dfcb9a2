# The AWS RoboMaker small warehouse (Gazebo world with Collada meshes), from the workplace's
# shared data beside the repository. Paths are relative to this file.
name: aws_warehouse
description: Three robots in the AWS small warehouse (roofed)
duration_s: 30.0
team:
  robots: 3
world:
  kind: sdf
  path: ${MURMUR_SHARED_DATA}/worlds/aws_small_warehouse/worlds/small_warehouse.world
sim:
  start_poses:
    - [0.0, -8.0, 1.2, 90.0]
    - [2.5, -8.0, 1.2, 90.0]
    - [-2.5, -8.0, 1.2, 90.0]
clock:
  max_real_time_factor: 4.0

# Experiments (docs/experiments.md): the AWS RoboMaker small warehouse (roofed,
# 14.0 x 20.9 x 10.2 m) with three robots. The configuration is one key,
# experiment.config: E1 | E2 | E3 | E4 (deploy/experiments/run_matrix.py sets it, with the
# trial's sim.start_seed); start poses are sampled near the floor, so none are listed here.
name: experiment_aws
description: Experiment matrix world - AWS small warehouse, 3 robots
duration_s: 300.0
team:
  robots: 3
world:
  kind: sdf
  path: ${MURMUR_SHARED_DATA}/worlds/aws_small_warehouse/worlds/small_warehouse.world
sim:
  start_seed: 101
  start_sampler:
    height_above_floor_m: 1.0
    min_separation_m: 2.0
    border_m: 1.0
clock:
  mode: lockstep
  max_real_time_factor: 0.0   # as fast as the team goes: lockstep keeps results load-independent
experiment:
  config: E1
monitor:
  config_name: E1

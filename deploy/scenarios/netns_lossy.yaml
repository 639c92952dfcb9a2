# Three robots, each in its own network namespace (world_sim and the monitor in a fourth):
# every robot's TEAM link loses 10 % of what it sends and delays it by 50 +- 5 ms.
# Needs root. One command (docs/network.md):
#   build/bin/murmur_launch --scenario deploy/scenarios/netns_lossy.yaml
name: netns_lossy
description: Three robots in network namespaces, 10 % loss and 50 +- 5 ms delay on every TEAM link
duration_s: 20.0
team:
  robots: 3
clock:
  mode: lockstep
  tick_period_s: 0.1
  max_real_time_factor: 4.0
  ack_timeout_s: 10.0
dds:
  sim_domain: 10
  team_domain: 11
robot:
  telemetry_period_s: 1.0
monitor:
  print_period_s: 1.0
launch:
  network:
    mode: netns
    link:
      loss_percent: 10.0
      delay_ms: 50.0
      jitter_ms: 5.0

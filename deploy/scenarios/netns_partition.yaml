# Three robots in network namespaces; robot 2's TEAM link is cut 5 s after the start
# (wall time) for 10 s, then healed. Cut and heal by hand in any netns run with
#   echo "partition 2" > <run folder>/netns.ctl      echo "heal 2" > <run folder>/netns.ctl
# Needs root:
#   build/bin/murmur_launch --scenario deploy/scenarios/netns_partition.yaml
name: netns_partition
description: Three robots in network namespaces, robot 2 partitioned for 10 s
duration_s: 30.0
team:
  robots: 3
clock:
  mode: lockstep
  tick_period_s: 0.1
  max_real_time_factor: 2.0
  ack_timeout_s: 10.0
dds:
  sim_domain: 10
  team_domain: 11
robot:
  telemetry_period_s: 1.0
launch:
  network:
    mode: netns
    partitions:
      - {robot: 2, start_s: 5.0, duration_s: 10.0}

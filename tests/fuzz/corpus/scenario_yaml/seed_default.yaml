# The default scenario: three robots, lockstep clock, everything on this machine.
# Every key has a working default; see docs/usage.md for the full list.
name: default
description: Three robots in lockstep with the live monitor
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
  team:
    bandwidth_bytes_per_s: 0
robot:
  telemetry_period_s: 1.0
monitor:
  print_period_s: 1.0

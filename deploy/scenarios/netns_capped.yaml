# Three robots in network namespaces with a 20 kB/s budget each: the DDS flow controller
# paces every robot's TEAM writers at 20 kB/s, user data goes by multicast on the TEAM bridge
# (one datagram per sample), and a tc token bucket caps the link at 40 kB/s, headroom for
# the discovery burst at start that the controller does not pace (measured: 32 kB/s at most
# over 5 s, 15 kB/s on average; docs/network.md). network.json in the run folder gives the
# measured bytes per robot. Needs root:
#   build/bin/murmur_launch --scenario deploy/scenarios/netns_capped.yaml
name: netns_capped
description: Three robots in network namespaces, 20 kB/s per robot on TEAM
duration_s: 30.0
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
    bandwidth_bytes_per_s: 20000
robot:
  telemetry_period_s: 1.0
monitor:
  print_period_s: 1.0
launch:
  network:
    mode: netns
    # Unsecured: with DDS-Security the authentication handshake (IP-fragmented ~5 kB datagrams
    # behind a 40 kB/s token bucket) did not complete within the 15 s of the cap test, so this
    # scenario measures the cap on plain RTPS (docs/network.md, docs/security.md). The lossy
    # and partition scenarios run secured.
    secure: false
    link:
      rate_bytes_per_s: 40000

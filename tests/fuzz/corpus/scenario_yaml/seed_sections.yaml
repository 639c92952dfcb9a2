name: fuzz
team:
  robots: 2
dds:
  team_domain: 21
  team:
    interfaces: [127.0.0.1]
    bandwidth_bytes_per_s: 20000
    max_message_size_bytes: 1400
world:
  kind: sdf
  path: worlds/small.world
  model_paths: [models, ../models]
robot:
  flag: true
  count: 4
  small: 9
  ratio: 0.25
  name: r
  names: [a, b]
  values: [1.5, 2.5]
  point: [1, 2, 3]
  mode: b
  inner:
    x: 2.0
    ids: [3, 4]

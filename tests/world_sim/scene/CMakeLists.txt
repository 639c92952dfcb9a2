murmur_add_test(test_world_scene
  SOURCES test_sdf_world_loader.cpp test_aws_warehouse.cpp test_procedural_warehouse.cpp
  LINK murmur::world_scene murmur::world_motion)

murmur_add_test(test_world_generators
  SOURCES test_procedural_office.cpp test_procedural_tunnels.cpp test_surface_nets.cpp
  LINK murmur::world_scene murmur::world_motion murmur::world_render
  TIMEOUT 300)

murmur_add_test(test_world_render
  SOURCES test_depth_renderer.cpp
  LINK murmur::world_render)

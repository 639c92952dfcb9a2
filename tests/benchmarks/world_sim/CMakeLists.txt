murmur_add_benchmark(bench_world_render
  SOURCES bench_depth_render.cpp
  LINK murmur::world_render murmur::world_scene)

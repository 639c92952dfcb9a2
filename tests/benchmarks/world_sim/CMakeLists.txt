murmur_add_benchmark(bench_world_render
  SOURCES bench_depth_render.cpp
  LINK murmur::world_render murmur::world_scene)

murmur_add_benchmark(bench_world_motion
  SOURCES bench_motion_tick.cpp
  LINK murmur::world_motion)

murmur_add_benchmark(bench_monitor_evaluation
  SOURCES bench_evaluation_grid.cpp
  LINK murmur::monitor_evaluation murmur::world_render murmur::world_scene)
murmur_add_benchmark(bench_monitor_live_views
  SOURCES bench_live_views.cpp
  LINK murmur::monitor_app)
murmur_add_benchmark(bench_monitor_team_evaluation
  SOURCES bench_team_evaluation.cpp
  LINK murmur::monitor_app murmur::world_render murmur::world_scene)
murmur_add_benchmark(bench_monitor_reachable_volume
  SOURCES bench_reachable_volume.cpp
  LINK murmur::monitor_app)

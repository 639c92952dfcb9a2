murmur_add_test(test_monitor_evaluation
  SOURCES
    test_evaluation_grid.cpp
    test_box_clip.cpp
    test_cell_ray.cpp
    test_exploration_metrics.cpp
    test_reachable_volume.cpp
    test_coverage_metrics.cpp
  LINK murmur::monitor_evaluation murmur::world_render murmur::world_scene murmur::world_motion)

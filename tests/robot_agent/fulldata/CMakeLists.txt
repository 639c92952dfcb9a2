murmur_add_test(test_fulldata
  SOURCES test_global_occupancy_grid.cpp test_full_data_mapper.cpp test_point_outbox.cpp
  LINK murmur::fulldata)
murmur_add_test(test_point_bus
  SOURCES test_point_bus.cpp
  LINK murmur::point_bus murmur::test_support)
murmur_add_test(test_global_frontiers
  SOURCES test_global_frontiers.cpp test_frontier_tracker.cpp
  LINK murmur::fulldata murmur::planning_grid_adapter)

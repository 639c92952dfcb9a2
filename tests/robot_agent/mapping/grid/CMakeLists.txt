murmur_add_test(test_mapping_grid
  SOURCES test_occupancy_grid.cpp
  LINK murmur::mapping_grid)

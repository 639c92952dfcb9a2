murmur_add_test(test_mapping_grid
  SOURCES test_voxel_traversal.cpp test_occupancy_grid.cpp
  LINK murmur::mapping_grid)

murmur_add_library(mapping_grid ALIAS murmur::mapping_grid
  SOURCES occupancy_grid.cpp
  PUBLIC_LINK murmur::geometry Eigen3::Eigen)

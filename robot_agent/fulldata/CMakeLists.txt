# Baseline E2 (full-data mapping): global occupancy grid, its local cut, point batches. Pure.
murmur_add_library(murmur_fulldata ALIAS murmur::fulldata
  SOURCES global_occupancy_grid.cpp global_frontiers.cpp frontier_tracker.cpp local_grid_cut.cpp point_outbox.cpp full_data_mapper.cpp
  PUBLIC_LINK murmur::wire murmur::mapping_grid murmur::mapping_frame murmur::mapping_update Eigen3::Eigen)

murmur_add_library(mapping_update ALIAS murmur::mapping_update
  SOURCES mc_ray_tracer.cpp novelty_filter.cpp component_updater.cpp
  PUBLIC_LINK murmur::mapping_grid murmur::mapping_gmm Eigen3::Eigen)

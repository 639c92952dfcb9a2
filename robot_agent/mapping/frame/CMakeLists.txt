# Depth image -> point cloud in the world frame (Sec. IV-A input).
murmur_add_library(mapping_frame ALIAS murmur::mapping_frame
  SOURCES depth_to_points.cpp
  PUBLIC_LINK murmur::sensor Eigen3::Eigen)

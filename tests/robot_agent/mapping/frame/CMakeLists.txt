murmur_add_test(test_depth_to_points
  SOURCES test_depth_to_points.cpp
  LINK murmur::mapping_frame)

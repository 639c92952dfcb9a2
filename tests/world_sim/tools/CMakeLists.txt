murmur_add_test(test_world_tools
  SOURCES test_world_tools.cpp
  LINK murmur::world_tools murmur::opencv_imgcodecs murmur::opencv_core)

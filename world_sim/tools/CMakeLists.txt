# tools: the work behind `world_sim render | info | topdown` (main.cpp parses the command line).
# OpenCV comes as murmur::opencv_* (common/cmake/MurmurOpenCV.cmake).
murmur_add_library(murmur_world_tools ALIAS murmur::world_tools
  SOURCES world_tools.cpp
  PUBLIC_LINK murmur::world_scene murmur::world_render Eigen3::Eigen
  PRIVATE_LINK murmur::opencv_imgcodecs murmur::opencv_imgproc murmur::opencv_core)

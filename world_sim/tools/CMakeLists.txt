# tools: the work behind `world_sim render | info | topdown` (main.cpp parses the command line).
# Debian ships OpenCV's modules without its CMake package here, so locate them directly.
find_path(MURMUR_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(MURMUR_OPENCV_CORE opencv_core REQUIRED)
find_library(MURMUR_OPENCV_IMGPROC opencv_imgproc REQUIRED)
find_library(MURMUR_OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)

murmur_add_library(murmur_world_tools ALIAS murmur::world_tools
  SOURCES world_tools.cpp
  PUBLIC_LINK murmur::world_scene murmur::world_render Eigen3::Eigen
  PRIVATE_LINK ${MURMUR_OPENCV_IMGCODECS} ${MURMUR_OPENCV_IMGPROC} ${MURMUR_OPENCV_CORE})
target_include_directories(murmur_world_tools SYSTEM PRIVATE ${MURMUR_OPENCV_INCLUDE_DIR})

find_path(MURMUR_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(MURMUR_OPENCV_CORE opencv_core REQUIRED)
find_library(MURMUR_OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)

murmur_add_test(test_world_tools
  SOURCES test_world_tools.cpp
  LINK murmur::world_tools ${MURMUR_OPENCV_IMGCODECS} ${MURMUR_OPENCV_CORE})
target_include_directories(test_world_tools SYSTEM PRIVATE ${MURMUR_OPENCV_INCLUDE_DIR})

# OpenCV's CMake package comes with libopencv-dev, which is not installed here (only the
# core/ml -dev packages are): fall back to the plain libraries and headers.
find_package(OpenCV QUIET COMPONENTS core ml)
if(OpenCV_FOUND)
  set(MURMUR_EM_OPENCV_LIBS opencv_core opencv_ml)
  set(MURMUR_EM_OPENCV_INCLUDE ${OpenCV_INCLUDE_DIRS})
else()
  find_path(MURMUR_EM_OPENCV_INCLUDE opencv2/ml.hpp PATH_SUFFIXES opencv4 REQUIRED)
  find_library(MURMUR_EM_OPENCV_CORE opencv_core REQUIRED)
  find_library(MURMUR_EM_OPENCV_ML opencv_ml REQUIRED)
  set(MURMUR_EM_OPENCV_LIBS ${MURMUR_EM_OPENCV_ML} ${MURMUR_EM_OPENCV_CORE})
endif()
murmur_add_benchmark(bench_mapping_em
  SOURCES bench_mapping_em.cpp
  LINK murmur::mapping_em murmur::mapping_frame ${MURMUR_EM_OPENCV_LIBS})
target_include_directories(bench_mapping_em SYSTEM PRIVATE ${MURMUR_EM_OPENCV_INCLUDE})

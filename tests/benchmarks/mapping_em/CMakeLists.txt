# OpenCV comes as murmur::opencv_* (common/cmake/MurmurOpenCV.cmake: Debian's component
# packages ship no CMake config).
murmur_add_benchmark(bench_mapping_em
  SOURCES bench_mapping_em.cpp
  LINK murmur::mapping_em murmur::mapping_frame murmur::opencv_ml murmur::opencv_core)

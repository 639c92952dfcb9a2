find_package(octomap REQUIRED)

murmur_add_benchmark(bench_mapping_grid
  SOURCES bench_mapping_grid.cpp
  LINK murmur::mapping_update murmur::mapping_grid murmur::mapping_gmm)
if(TARGET bench_mapping_grid)
  target_include_directories(bench_mapping_grid SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(bench_mapping_grid PRIVATE ${OCTOMAP_LIBRARIES})
endif()

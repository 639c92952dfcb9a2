find_package(octomap REQUIRED)

murmur_add_benchmark(bench_mapping_pipeline
  SOURCES bench_mapping_pipeline.cpp
  LINK murmur::mapping_pipeline murmur::mapping_gmm murmur::world_render murmur::world_scene)
if(TARGET bench_mapping_pipeline)
  target_include_directories(bench_mapping_pipeline SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(bench_mapping_pipeline PRIVATE ${OCTOMAP_LIBRARIES})
endif()

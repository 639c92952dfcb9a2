# Benchmarks mirror the source tree: tests/benchmarks/<area>/CMakeLists.txt.
foreach(dir world_sim mapping_em mapping_grid mapping_pipeline planning fulldata monitor network)
  add_subdirectory(${dir})
endforeach()

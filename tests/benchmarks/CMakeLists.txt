# Benchmarks mirror the source tree: tests/benchmarks/<area>/CMakeLists.txt.
foreach(dir common world_sim mapping_em mapping_grid mapping_pipeline planning monitor network)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

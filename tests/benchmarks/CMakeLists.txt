# Benchmarks mirror the source tree: tests/benchmarks/<module>/CMakeLists.txt.
foreach(dir common world_sim robot_agent/mapping robot_agent/planning monitor network)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

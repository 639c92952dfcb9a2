# Tests mirror the source tree; benchmarks live in tests/benchmarks.
add_subdirectory(support)
set(MURMUR_TEST_DIRS
  common common/geometry idl
  world_sim/app world_sim/scene world_sim/render world_sim/motion world_sim/tools
  robot_agent/app robot_agent/dds robot_agent/mapping robot_agent/planning robot_agent/sharing robot_agent/fulldata experiments
  monitor/traffic monitor/evaluation monitor/dashboard
  deploy integration network security fuzz)
foreach(dir ${MURMUR_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(MURMUR_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()

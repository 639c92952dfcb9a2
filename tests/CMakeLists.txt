# Tests mirror the source tree; benchmarks live in tests/benchmarks. This list registers every
# test folder: a folder left out here is not built, and a folder named here must exist.
add_subdirectory(support)
set(MURMUR_TEST_DIRS
  common common/geometry idl
  world_sim/app world_sim/scene world_sim/render world_sim/motion world_sim/tools
  robot_agent/app robot_agent/dds robot_agent/mapping robot_agent/planning robot_agent/sharing robot_agent/fulldata experiments
  monitor/traffic monitor/evaluation monitor/dashboard monitor/team monitor/terminal monitor/dds monitor/app monitor/recording
  deploy integration network security fuzz)
foreach(dir ${MURMUR_TEST_DIRS})
  add_subdirectory(${dir})
endforeach()
if(MURMUR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

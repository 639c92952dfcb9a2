murmur_add_test(test_netns_plan
  SOURCES test_netns_plan.cpp
  LINK murmur::netns)
murmur_add_test(test_launcher_terminal
  SOURCES test_launcher_terminal.cpp
  LINK murmur::test_support
  TIMEOUT 240)
if(MURMUR_BUILD_TESTS)
  # The test runs the built executables.
  add_dependencies(test_launcher_terminal murmur_launch world_sim robot_agent monitor)
endif()
murmur_add_test(test_launcher_geofence
  SOURCES test_launcher_geofence.cpp
  LINK murmur::launch)
murmur_add_test(test_map_safety
  SOURCES test_map_safety.cpp test_mesh_solids.cpp test_component_filter.cpp
  LINK murmur::map_safety murmur::world_scene)
murmur_add_test(test_map_safety_cli
  SOURCES test_map_safety_cli.cpp
  LINK murmur::map_safety murmur::world_scene)
if(MURMUR_BUILD_TESTS)
  # The test runs the built executable.
  add_dependencies(test_map_safety_cli map_safety)
endif()
murmur_add_test(test_version_flags
  SOURCES test_version_flags.cpp
  LINK murmur::build_info)
if(MURMUR_BUILD_TESTS)
  # The test runs every built executable.
  add_dependencies(test_version_flags murmur_programs murmur_tools)
endif()

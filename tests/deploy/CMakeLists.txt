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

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
if(MURMUR_BUILD_TESTS)
  # murmur_launch --check, and docs/configuration.md against the config structs and the
  # programs' defaults; both run the built executables.
  add_test(NAME deploy_launch_check
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_launch_check.py ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(deploy_launch_check PROPERTIES TIMEOUT 240)
  add_test(NAME docs_configuration_reference
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/deploy/docs/config_reference.py --check
                   --bin-dir ${CMAKE_BINARY_DIR}/bin --out ${CMAKE_SOURCE_DIR}/docs/configuration.md)
  set_tests_properties(docs_configuration_reference PROPERTIES TIMEOUT 240)
endif()
murmur_add_test(test_namespace_forward
  SOURCES test_namespace_forward.cpp
  LINK murmur::launch
  LABELS network)

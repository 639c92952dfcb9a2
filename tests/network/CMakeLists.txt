# Network-namespace tests (docs/network.md): need root; each skips with the reason otherwise.
murmur_add_test(test_netns_links
  SOURCES test_netns_links.cpp netns_probe.cpp
  LINK murmur::netns
  LABELS network
  TIMEOUT 120
  RUN_SERIAL)
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_netns_links murmur_link_delayer)
endif()

# Whole runs through the launcher in namespace mode.
find_package(nlohmann_json 3 REQUIRED)
murmur_add_test(test_netns_team
  SOURCES test_netns_team.cpp netns_probe.cpp ${PROJECT_SOURCE_DIR}/tests/integration/launch_runner.cpp
  LINK murmur::netns murmur::test_support nlohmann_json::nlohmann_json
  LABELS network
  TIMEOUT 400
  RUN_SERIAL)
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_netns_team murmur_launch murmur_link_delayer world_sim robot_agent monitor)
endif()

# Late join and SIGKILL restart, processes started one by one inside their namespaces.
murmur_add_test(test_netns_recovery
  SOURCES test_netns_recovery.cpp netns_probe.cpp ${PROJECT_SOURCE_DIR}/tests/integration/launch_runner.cpp
          ${PROJECT_SOURCE_DIR}/tests/integration/team_processes.cpp
  LINK murmur::netns murmur::test_support murmur::mapping_gmm murmur::sharing nlohmann_json::nlohmann_json
  LABELS network
  TIMEOUT 300
  RUN_SERIAL)
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_netns_recovery murmur_link_delayer world_sim robot_agent)
endif()

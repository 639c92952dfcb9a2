find_package(nlohmann_json 3 REQUIRED)
murmur_add_test(test_launch
  SOURCES test_launch.cpp launch_runner.cpp
  LINK murmur::test_support nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 240)
murmur_add_test(test_team_convergence
  SOURCES test_team_convergence.cpp launch_runner.cpp team_processes.cpp
  LINK murmur::test_support murmur::mapping_gmm murmur::sharing nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)
# The launcher runs the built executables: build them before the tests.
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_launch murmur_launch world_sim robot_agent monitor)
  add_dependencies(test_team_convergence murmur_launch world_sim robot_agent monitor)
endif()

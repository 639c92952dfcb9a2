# Experiments (issue 8): the aggregation against constructed CSVs, the map thickness against
# constructed .ply files, the runner's resume rule, a 2-robot E2 run on the launcher, and the
# quick matrix end to end.
find_package(nlohmann_json 3 REQUIRED)
if(MURMUR_BUILD_TESTS)
  add_test(NAME experiments_aggregate COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_aggregate.py)
  set_tests_properties(experiments_aggregate PROPERTIES TIMEOUT 60)
  add_test(NAME experiments_run_matrix COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_run_matrix.py)
  set_tests_properties(experiments_run_matrix PROPERTIES TIMEOUT 60)
  add_test(NAME experiments_map_thickness COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_map_thickness.py)
  set_tests_properties(experiments_map_thickness PROPERTIES TIMEOUT 60)
  add_test(NAME experiments_worlds_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_worlds_table.py)
  set_tests_properties(experiments_worlds_table PROPERTIES TIMEOUT 60)
  add_test(NAME experiments_ab_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ab_table.py)
  set_tests_properties(experiments_ab_table PROPERTIES TIMEOUT 60)
endif()
murmur_add_test(test_experiment_runs
  SOURCES test_experiment_runs.cpp ../integration/launch_runner.cpp
  LINK murmur::test_support nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 600)
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_experiment_runs murmur_launch world_sim robot_agent monitor)
endif()

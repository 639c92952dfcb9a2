murmur_add_test(test_lockstep_coordinator SOURCES test_lockstep_coordinator.cpp LINK murmur::world_sim_core)
murmur_add_test(test_robot_fleet SOURCES test_robot_fleet.cpp LINK murmur::world_sim_core)
murmur_add_test(test_scenario_worlds SOURCES test_scenario_worlds.cpp LINK murmur::world_sim_app)

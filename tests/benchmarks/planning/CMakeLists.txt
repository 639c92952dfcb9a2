find_package(nlohmann_json 3 REQUIRED)
murmur_add_benchmark(bench_planning SOURCES bench_planning.cpp LINK murmur::planning)
murmur_add_benchmark(bench_exploration_planner SOURCES bench_exploration_planner.cpp LINK murmur::planning_grid_adapter)
murmur_add_benchmark(solo_explore SOURCES solo_explore.cpp LINK murmur::test_solo murmur::world_sim_app CLI11::CLI11 nlohmann_json::nlohmann_json)

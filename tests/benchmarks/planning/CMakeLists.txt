find_package(nlohmann_json 3 REQUIRED)
murmur_add_benchmark(bench_planning SOURCES bench_planning.cpp LINK murmur::planning)
murmur_add_benchmark(bench_exploration_planner SOURCES bench_exploration_planner.cpp LINK murmur::planning_grid_adapter)

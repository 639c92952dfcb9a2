murmur_add_benchmark(bench_planning SOURCES bench_planning.cpp LINK murmur::planning)

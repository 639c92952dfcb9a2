# Planning (Sec. V): pure libraries, no DDS, files or clocks.
murmur_add_library(murmur_planning ALIAS murmur::planning
  SOURCES
    grid_snapshot.cpp
    motion_primitives.cpp
    safe_set.cpp
    beam_csqmi.cpp
    camera_model.cpp
    information_reward.cpp
    view_prefix_cache.cpp
    distance_field.cpp
    mcts.cpp
    exploration_problem.cpp
  PUBLIC_LINK murmur::motion Eigen3::Eigen)

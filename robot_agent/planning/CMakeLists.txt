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
    view_library.cpp
    exploration_planner.cpp
    contact_map.cpp
    trail_retreat.cpp
    travel_graph.cpp
    guided_motion.cpp
    own_evidence.cpp
    plan_supervisor.cpp
    geofence.cpp
  PUBLIC_LINK murmur::motion murmur::geometry murmur::sensor Eigen3::Eigen)

# Adapter from the mapping's sliding grid to the planner's GridSnapshot (kept out of
# murmur::planning so that the planner does not depend on the mapping code).
murmur_add_library(murmur_planning_grid_adapter ALIAS murmur::planning_grid_adapter
  SOURCES grid_snapshot_builder.cpp
  PUBLIC_LINK murmur::planning murmur::mapping_grid)

murmur_add_test(test_mapping_node_team SOURCES test_mapping_node_team.cpp LINK murmur::robot_agent_app)
murmur_add_test(test_planning_node SOURCES test_planning_node.cpp test_planning_node_evidence.cpp LINK murmur::robot_agent_app)
murmur_add_test(test_team_frontiers SOURCES test_team_frontiers.cpp LINK murmur::robot_agent_app)
murmur_add_test(test_robot_agent_config SOURCES test_robot_agent_config.cpp LINK murmur::robot_agent_app)
murmur_add_test(test_support_threshold_bytes
  SOURCES test_support_threshold_bytes.cpp
  LINK murmur::robot_agent_app murmur::world_render murmur::world_scene murmur::test_support)
murmur_add_test(test_team_digest_replay
  SOURCES test_team_digest_replay.cpp
  LINK murmur::robot_agent_app murmur::world_render murmur::world_scene murmur::world_sim_core)
murmur_add_test(test_map_backend_parts SOURCES test_map_backend_parts.cpp LINK murmur::robot_agent_app)

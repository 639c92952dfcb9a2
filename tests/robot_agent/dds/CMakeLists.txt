murmur_add_test(test_map_delta_codec SOURCES test_map_delta_codec.cpp LINK murmur::robot_agent_dds)
murmur_add_test(test_malicious_teammate SOURCES test_malicious_teammate.cpp
  LINK murmur::robot_agent_app murmur::test_support TIMEOUT 90)

murmur_add_test(test_monitor_team_decoding SOURCES test_team_decoding.cpp LINK murmur::monitor_dds)
murmur_add_test(test_monitor_wire_statistics SOURCES test_wire_statistics.cpp LINK murmur::monitor_dds murmur::test_support TIMEOUT 90)
murmur_add_test(test_monitor_map_traffic SOURCES test_map_traffic.cpp LINK murmur::monitor_dds murmur::test_support TIMEOUT 60)

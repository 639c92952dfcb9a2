murmur_add_test(test_traffic_meter SOURCES test_traffic_meter.cpp LINK murmur::monitor_traffic)
murmur_add_test(test_wire_meter SOURCES test_wire_meter.cpp LINK murmur::monitor_traffic)

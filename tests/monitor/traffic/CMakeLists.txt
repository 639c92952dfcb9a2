murmur_add_test(test_traffic_meter SOURCES test_traffic_meter.cpp LINK murmur::monitor_traffic)

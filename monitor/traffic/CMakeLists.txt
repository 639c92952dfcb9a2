murmur_add_library(murmur_monitor_traffic ALIAS murmur::monitor_traffic
  SOURCES traffic_meter.cpp wire_meter.cpp wire_apportion.cpp)

murmur_add_library(murmur_monitor_dds ALIAS murmur::monitor_dds
  SOURCES monitor_bus.cpp
  PUBLIC_LINK murmur::dds)

murmur_add_library(murmur_monitor_dds ALIAS murmur::monitor_dds
  SOURCES monitor_bus.cpp rtps_sent_reader.cpp team_decoding.cpp
  PUBLIC_LINK murmur::dds murmur::wire murmur::monitor_team murmur::monitor_traffic)

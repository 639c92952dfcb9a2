murmur_add_library(murmur_monitor_app ALIAS murmur::monitor_app
  SOURCES monitor_app.cpp
  PUBLIC_LINK murmur::monitor_dds murmur::monitor_traffic murmur::monitor_evaluation murmur::world_scene murmur::config murmur::logging murmur::util murmur::cli)

murmur_add_library(murmur_robot_agent_dds ALIAS murmur::robot_agent_dds
  SOURCES robot_bus.cpp
  PUBLIC_LINK murmur::dds)

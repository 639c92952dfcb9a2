murmur_add_library(murmur_robot_agent_dds ALIAS murmur::robot_agent_dds
  SOURCES robot_bus.cpp map_delta_codec.cpp view_delta_codec.cpp
  PUBLIC_LINK murmur::dds murmur::sharing murmur::mapping_pipeline murmur::planning murmur::motion)

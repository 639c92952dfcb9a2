murmur_add_library(murmur_world_sim_dds ALIAS murmur::world_sim_dds
  SOURCES sim_bus.cpp
  PUBLIC_LINK murmur::dds murmur::motion)

find_package(nlohmann_json 3 REQUIRED)

murmur_add_library(murmur_world_sim_core ALIAS murmur::world_sim_core
  SOURCES lockstep_coordinator.cpp)

murmur_add_library(murmur_world_sim_app ALIAS murmur::world_sim_app
  SOURCES world_sim_app.cpp
  PUBLIC_LINK murmur::world_sim_core murmur::world_sim_dds murmur::config murmur::logging murmur::util
              nlohmann_json::nlohmann_json murmur::cli)

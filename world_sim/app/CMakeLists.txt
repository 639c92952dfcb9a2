find_package(nlohmann_json 3 REQUIRED)

murmur_add_library(murmur_world_sim_core ALIAS murmur::world_sim_core
  SOURCES lockstep_coordinator.cpp robot_fleet.cpp
  PUBLIC_LINK murmur::world_motion murmur::world_scene murmur::world_render murmur::config)

murmur_add_library(murmur_world_sim_app ALIAS murmur::world_sim_app
  SOURCES world_sim_app.cpp
  PUBLIC_LINK murmur::world_sim_core murmur::world_sim_dds murmur::world_tools murmur::config murmur::logging murmur::util
              nlohmann_json::nlohmann_json murmur::cli)

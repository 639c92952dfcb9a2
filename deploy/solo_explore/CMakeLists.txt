# solo_explore: one robot exploring a scenario's world in-process (world_sim, robot_agent and
# monitor cores, no DDS): the planner's debugging tool and the exploration bench. The core
# (murmur::solo_explorer) is the loop; main.cpp reads the scenario and prints.
find_package(nlohmann_json 3 REQUIRED)

murmur_add_library(murmur_solo_explorer ALIAS murmur::solo_explorer
  SOURCES solo_explorer.cpp
  PUBLIC_LINK murmur::robot_agent_app murmur::monitor_evaluation murmur::world_render murmur::world_motion
              murmur::world_scene)

add_executable(solo_explore main.cpp)
target_link_libraries(solo_explore PRIVATE murmur::solo_explorer murmur::map_safety murmur::world_sim_app murmur::build_info CLI11::CLI11
                      nlohmann_json::nlohmann_json murmur::warnings)
set_target_properties(solo_explore PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

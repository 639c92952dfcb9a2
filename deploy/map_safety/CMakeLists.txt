# map_safety: a saved map's refilled local grid and the planner's safe set against the world's
# mesh. The core (murmur::map_safety) is pure: a store, a mesh and configs in, a report out;
# main.cpp reads the files and prints.
find_package(nlohmann_json 3 REQUIRED)
include(GNUInstallDirs)

murmur_add_library(murmur_map_safety_lib ALIAS murmur::map_safety
  SOURCES map_safety.cpp mesh_solids.cpp cell_blame.cpp component_filter.cpp report_json.cpp
  PUBLIC_LINK murmur::planning_grid_adapter murmur::mapping_update murmur::mapping_gmm murmur::world_motion murmur::world_scene
              murmur::config nlohmann_json::nlohmann_json Eigen3::Eigen)

add_executable(map_safety main.cpp)
# robot_agent_app and world_sim_core for the scenario sections (PlanningSection, BodiesSection).
target_link_libraries(map_safety PRIVATE murmur::map_safety murmur::robot_agent_app murmur::world_sim_core murmur::build_info CLI11::CLI11
                      murmur::warnings)
set_target_properties(map_safety PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

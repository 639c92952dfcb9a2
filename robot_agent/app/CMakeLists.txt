# nlohmann/json.hpp (header-only, /usr/include) writes the full-data report; no find_package
# here: a second nlohmann_json import in this scope hides the target from later directories.
murmur_add_library(murmur_robot_agent_app ALIAS murmur::robot_agent_app
  SOURCES robot_agent_app.cpp gmm_backend.cpp ingest_log.cpp plan_report.cpp incarnation_store.cpp checkpoint_file.cpp mapping_node.cpp planning_node.cpp planner_view.cpp search_worker.cpp team_frontiers.cpp full_data_node.cpp
  PUBLIC_LINK murmur::robot_agent_dds murmur::point_bus murmur::fulldata murmur::mapping_pipeline murmur::mapping_gmm murmur::sharing murmur::planning murmur::planning_grid_adapter murmur::config murmur::logging murmur::util murmur::cli)

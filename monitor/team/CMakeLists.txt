# team: what the monitor knows of each robot (telemetry over time) and of the team's map.
find_package(nlohmann_json 3 REQUIRED)
murmur_add_library(murmur_monitor_team ALIAS murmur::monitor_team
  SOURCES robot_tracker.cpp team_map_view.cpp
  PUBLIC_LINK Eigen3::Eigen nlohmann_json::nlohmann_json)

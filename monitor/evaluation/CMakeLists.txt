# evaluation: the independent evaluation grid (OctoMap), exploration metrics and the ground-truth
# reachable volume with its coverage, the top-down view of the dashboard. Pure, no DDS.
find_package(octomap REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

murmur_add_library(murmur_monitor_evaluation ALIAS murmur::monitor_evaluation
  SOURCES
    evaluation_grid.cpp
    exploration_metrics.cpp
    grid_file.cpp
    reachable_volume.cpp
    coverage_metrics.cpp
    top_down_view.cpp
  PUBLIC_LINK murmur::geometry murmur::sensor Eigen3::Eigen nlohmann_json::nlohmann_json murmur::world_scene ${OCTOMAP_LIBRARIES}
  PRIVATE_LINK murmur::world_motion)
target_include_directories(murmur_monitor_evaluation SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})

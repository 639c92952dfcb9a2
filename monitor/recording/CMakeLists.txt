find_package(nlohmann_json 3 REQUIRED)
murmur_add_library(murmur_monitor_recording ALIAS murmur::monitor_recording
  SOURCES run_recorder.cpp
  PUBLIC_LINK murmur::recording murmur::dds murmur::config murmur::monitor_team Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_LINK murmur::idl_schemas murmur::build_info)

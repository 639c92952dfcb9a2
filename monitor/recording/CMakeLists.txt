murmur_add_library(murmur_monitor_recording ALIAS murmur::monitor_recording
  SOURCES run_recorder.cpp
  PUBLIC_LINK murmur::recording murmur::dds murmur::config Eigen3::Eigen
  PRIVATE_LINK murmur::idl_schemas murmur::build_info)

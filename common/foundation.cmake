# Included from common/CMakeLists.txt: config, logging, utilities and the DDS layer.
murmur_add_library(murmur_util ALIAS murmur::util
  SOURCES util/shutdown.cpp util/dump_request.cpp
  PUBLIC_LINK Threads::Threads)

murmur_add_library(murmur_config ALIAS murmur::config
  SOURCES config/config_error.cpp config/yaml_reader.cpp config/scenario_document.cpp
  PUBLIC_LINK yaml-cpp Eigen3::Eigen)

murmur_add_library(murmur_logging ALIAS murmur::logging
  SOURCES logging/logging.cpp
  PUBLIC_LINK spdlog::spdlog)

find_package(tinyxml2 REQUIRED)  # reads the user's Fast DDS profiles file (qos_profiles.cpp)
murmur_add_library(murmur_dds ALIAS murmur::dds
  SOURCES dds/dds_config.cpp dds/qos_presets.cpp dds/qos_profiles.cpp dds/participant_qos.cpp dds/dds_node.cpp dds/security_qos.cpp
  PUBLIC_LINK murmur::msgs murmur::config murmur::util murmur::sensor fastrtps fastcdr
  PRIVATE_LINK tinyxml2::tinyxml2)

find_package(nlohmann_json 3 REQUIRED)
murmur_add_library(murmur_cli ALIAS murmur::cli
  SOURCES cli/process_options.cpp
  PUBLIC_LINK murmur::config murmur::build_info CLI11::CLI11 nlohmann_json::nlohmann_json)

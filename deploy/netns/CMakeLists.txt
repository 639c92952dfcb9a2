find_package(nlohmann_json 3 REQUIRED)

# The network-namespace test hosts (docs/network.md): topology, set-up/tear-down, impairments.
murmur_add_library(murmur_netns_lib ALIAS murmur::netns
  SOURCES emulation_config.cpp topology.cpp command_runner.cpp netns_host.cpp delay_line.cpp frame_checksum.cpp
  PUBLIC_LINK murmur::config
  PRIVATE_LINK nlohmann_json::nlohmann_json)

add_executable(murmur_link_delayer link_delayer_main.cpp)
target_link_libraries(murmur_link_delayer PRIVATE murmur::netns murmur::cli murmur::warnings)
set_target_properties(murmur_link_delayer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(murmur_netns netns_main.cpp)
target_link_libraries(murmur_netns PRIVATE murmur::netns murmur::cli murmur::util murmur::warnings)
set_target_properties(murmur_netns PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(murmur_netns murmur_link_delayer)

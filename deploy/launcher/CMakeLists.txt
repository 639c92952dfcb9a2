murmur_add_library(murmur_launch_lib ALIAS murmur::launch
  SOURCES process_supervisor.cpp launcher.cpp
  PUBLIC_LINK murmur::config murmur::dds murmur::util murmur::cli)

add_executable(murmur_launch main.cpp)
target_link_libraries(murmur_launch PRIVATE murmur::launch murmur::warnings)
set_target_properties(murmur_launch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The namespace test hosts are the launcher's dependency (deploy/CMakeLists.txt lists only the launcher).
if(NOT TARGET murmur::netns)
  add_subdirectory(${PROJECT_SOURCE_DIR}/deploy/netns ${PROJECT_BINARY_DIR}/deploy/netns)
endif()

murmur_add_library(murmur_launch_lib ALIAS murmur::launch
  SOURCES process_supervisor.cpp launcher.cpp netns_session.cpp namespace_forward.cpp
  PUBLIC_LINK murmur::config murmur::dds murmur::util murmur::cli murmur::netns murmur::world_scene)

add_executable(murmur_launch main.cpp)
target_link_libraries(murmur_launch PRIVATE murmur::launch murmur::warnings)
set_target_properties(murmur_launch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(murmur_launch murmur_link_delayer murmur_netns)
# The PKI script beside the executable, so that a build folder anywhere (or an installed bin/)
# finds it without the source tree.
add_custom_command(TARGET murmur_launch POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/deploy/security/make-certs ${PROJECT_BINARY_DIR}/bin/make-certs)

# robot_agent: one process per robot (mapping, view library, planner).
foreach(part mapping planning sharing fulldata)
  add_subdirectory(${part})
endforeach()
add_subdirectory(dds)
# Baseline E2's point sharing on TEAM (its own target: dds/CMakeLists.txt is the bus's).
murmur_add_library(murmur_point_bus ALIAS murmur::point_bus
  SOURCES dds/point_bus.cpp
  PUBLIC_LINK murmur::dds murmur::fulldata)
add_subdirectory(app)

add_executable(robot_agent main.cpp)
target_link_libraries(robot_agent PRIVATE murmur::robot_agent_app murmur::warnings)
set_target_properties(robot_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

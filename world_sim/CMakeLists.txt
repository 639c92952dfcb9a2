# world_sim: ground truth of every experiment (clock, world, depth cameras, robot motion).
foreach(part scene render motion tools)
  add_subdirectory(${part})
endforeach()
add_subdirectory(dds)
add_subdirectory(app)

add_executable(world_sim main.cpp)
target_link_libraries(world_sim PRIVATE murmur::world_sim_app murmur::warnings)
set_target_properties(world_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# monitor: passive ground station (traffic, evaluation grid, live views, run reports).
foreach(part evaluation traffic team terminal dashboard recording)
  add_subdirectory(${part})
endforeach()
add_subdirectory(dds)
add_subdirectory(app)

add_executable(monitor main.cpp)
target_link_libraries(monitor PRIVATE murmur::monitor_app murmur::warnings)
set_target_properties(monitor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The plot script beside the executable (monitor looks there first, then in the source tree).
add_custom_command(TARGET monitor POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_run.py ${PROJECT_BINARY_DIR}/bin/plot_run.py)

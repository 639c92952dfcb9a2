add_subdirectory(launcher)
add_subdirectory(map_safety)
add_subdirectory(solo_explore)

# Everything a run needs and nothing else (`deploy/murmur.sh run` builds only this).
set(MURMUR_PROGRAMS murmur_launch robot_agent world_sim monitor murmur_link_delayer murmur_netns map_safety)
add_custom_target(murmur_programs DEPENDS ${MURMUR_PROGRAMS})
# The user tools besides (built by the default target, installed with the programs).
set(MURMUR_TOOLS solo_explore)
add_custom_target(murmur_tools DEPENDS ${MURMUR_TOOLS})

# `cmake --install build --prefix DIR`: the programs with the scripts they look for beside
# themselves (the monitor's plot script, the launcher's PKI script), and the scenarios.
install(TARGETS ${MURMUR_PROGRAMS} ${MURMUR_TOOLS} RUNTIME DESTINATION bin)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/monitor/plots/plot_run.py ${PROJECT_SOURCE_DIR}/deploy/security/make-certs
        DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/scenarios/ DESTINATION share/murmur/scenarios)

add_library(murmur_test_support STATIC test_domain.cpp)
add_library(murmur::test_support ALIAS murmur_test_support)
target_include_directories(murmur_test_support PUBLIC ${PROJECT_SOURCE_DIR})

# One robot exploring in-process (world_sim, robot_agent and monitor cores, no DDS).
add_library(murmur_test_solo STATIC solo_explorer.cpp)
add_library(murmur::test_solo ALIAS murmur_test_solo)
target_include_directories(murmur_test_solo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(murmur_test_solo PUBLIC murmur::robot_agent_app murmur::monitor_evaluation murmur::world_render
                      murmur::world_motion murmur::world_scene)

murmur_add_test(test_config SOURCES test_config.cpp LINK murmur::world_sim_app)
murmur_add_test(test_bounded_queue SOURCES test_bounded_queue.cpp LINK murmur::util)
murmur_add_test(test_flow_controller SOURCES test_flow_controller.cpp LINK murmur::dds murmur::test_support TIMEOUT 120)
murmur_add_test(test_qos_profiles SOURCES test_qos_profiles.cpp LINK murmur::dds murmur::test_support TIMEOUT 120)

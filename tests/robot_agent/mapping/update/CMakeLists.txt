murmur_add_test(test_mapping_update
  SOURCES test_mc_ray_tracer.cpp test_novelty_filter.cpp test_component_updater.cpp
  LINK murmur::mapping_update)

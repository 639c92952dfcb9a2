murmur_add_test(test_planning_motion_primitives SOURCES test_motion_primitives.cpp LINK murmur::planning)
murmur_add_test(test_planning_safe_set SOURCES test_safe_set.cpp LINK murmur::planning)
murmur_add_test(test_planning_beam_csqmi SOURCES test_beam_csqmi.cpp LINK murmur::planning)

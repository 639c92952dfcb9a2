murmur_add_test(test_netns_plan
  SOURCES test_netns_plan.cpp
  LINK murmur::netns)

# Network-namespace tests (docs/network.md): need root; each skips with the reason otherwise.
murmur_add_test(test_netns_links
  SOURCES test_netns_links.cpp netns_probe.cpp
  LINK murmur::netns
  LABELS network
  TIMEOUT 120
  RUN_SERIAL)
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_netns_links murmur_link_delayer)
endif()


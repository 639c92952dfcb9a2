# DDS-Security (docs/security.md): property builder, certificate script, secured participants,
# credential checks, ingest limits against a flooding teammate.
murmur_add_test(test_ingest_limiter SOURCES test_ingest_limiter.cpp LINK murmur::sharing)
murmur_add_test(test_secured_catch_up SOURCES test_secured_catch_up.cpp LINK murmur::sharing)
murmur_add_test(test_malformed_sample SOURCES test_malformed_sample.cpp LINK murmur::dds murmur::test_support TIMEOUT 60 LABELS dds)
murmur_add_test(test_flood SOURCES test_flood.cpp LINK murmur::robot_agent_app murmur::test_support TIMEOUT 120 LABELS dds)
find_program(MURMUR_OPENSSL openssl)
if(NOT MURMUR_OPENSSL)
  message(STATUS "murmur: openssl not found, security tests skipped")
  return()
endif()
murmur_add_test(test_security_qos SOURCES test_security_qos.cpp LINK murmur::dds)
murmur_add_test(test_credentials SOURCES test_credentials.cpp LINK murmur::dds murmur::test_support)
murmur_add_test(test_secure_team SOURCES test_secure_team.cpp LINK murmur::dds murmur::test_support
  TIMEOUT 180 LABELS dds)
murmur_add_test(test_secure_node SOURCES test_secure_node.cpp LINK murmur::dds murmur::test_support
  TIMEOUT 120 LABELS dds)
# A robot whose secured path opens late gets the map deltas written before (TRANSIENT_LOCAL history).
murmur_add_test(test_late_path SOURCES test_late_path.cpp LINK murmur::robot_agent_dds murmur::test_support
  TIMEOUT 120 LABELS dds)
# Needs dumpcap (Debian package tshark) and capture rights on loopback; skips otherwise.
murmur_add_test(test_capture SOURCES test_capture.cpp LINK murmur::dds murmur::test_support
  TIMEOUT 120 LABELS dds RUN_SERIAL)

# A whole launcher run in network-namespace mode, secured by default (needs root; skips otherwise).
find_package(nlohmann_json 3 REQUIRED)
murmur_add_test(test_netns_secure
  SOURCES test_netns_secure.cpp ${PROJECT_SOURCE_DIR}/tests/network/netns_probe.cpp ${PROJECT_SOURCE_DIR}/tests/integration/launch_runner.cpp
  LINK murmur::netns murmur::test_support nlohmann_json::nlohmann_json
  LABELS network
  TIMEOUT 300
  RUN_SERIAL)
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_netns_secure murmur_launch murmur_link_delayer world_sim robot_agent monitor)
endif()

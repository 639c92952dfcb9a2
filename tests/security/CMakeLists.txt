# DDS-Security (docs/security.md): property builder, certificate script, secured participants.
find_program(MURMUR_OPENSSL openssl)
if(NOT MURMUR_OPENSSL)
  message(STATUS "murmur: openssl not found, security tests skipped")
  return()
endif()
murmur_add_test(test_security_qos SOURCES test_security_qos.cpp LINK murmur::dds)
murmur_add_test(test_secure_team SOURCES test_secure_team.cpp LINK murmur::dds murmur::test_support
  TIMEOUT 180 LABELS dds)

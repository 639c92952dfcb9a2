murmur_add_test(test_idl_roundtrip SOURCES test_idl_roundtrip.cpp LINK murmur::dds murmur::wire murmur::test_support TIMEOUT 180)

murmur_add_test(test_mapping_gmm
  SOURCES test_gmm_store.cpp test_gmm_codec.cpp
  LINK murmur::mapping_gmm)

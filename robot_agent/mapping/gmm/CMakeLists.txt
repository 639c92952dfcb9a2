murmur_add_library(mapping_gmm ALIAS murmur::mapping_gmm
  SOURCES gmm_store.cpp gmm_codec.cpp gmm_file.cpp
  PUBLIC_LINK murmur::geometry Eigen3::Eigen)

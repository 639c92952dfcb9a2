add_library(murmur_test_support STATIC test_domain.cpp)
add_library(murmur::test_support ALIAS murmur_test_support)
target_include_directories(murmur_test_support PUBLIC ${PROJECT_SOURCE_DIR})

murmur_add_test(test_geometry SOURCES test_voxel_traversal.cpp test_splitmix64.cpp LINK murmur::geometry)

# render: Embree depth cameras over a world's triangles. No DDS.
find_package(embree 3 REQUIRED)

murmur_add_library(murmur_world_render ALIAS murmur::world_render
  SOURCES
    camera_model.cpp
    thread_pool.cpp
    depth_renderer.cpp
  PUBLIC_LINK murmur::world_scene murmur::sensor Eigen3::Eigen Threads::Threads
  PRIVATE_LINK embree)

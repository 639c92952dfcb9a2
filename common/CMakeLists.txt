# common: the DDS layer and shared infrastructure, and the small pure pieces every process
# shares (geometry/: the cell box, the voxel walk, the seeded generator).
add_library(murmur_geometry INTERFACE)
add_library(murmur::geometry ALIAS murmur_geometry)
target_include_directories(murmur_geometry INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(murmur_geometry INTERFACE Eigen3::Eigen)

murmur_add_library(murmur_motion ALIAS murmur::motion
  SOURCES motion/poly_trajectory.cpp
  PUBLIC_LINK Eigen3::Eigen)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/foundation.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/foundation.cmake)
endif()

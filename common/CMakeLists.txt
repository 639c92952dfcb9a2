# common: the DDS layer and shared infrastructure (nothing algorithmic).
murmur_add_library(murmur_motion ALIAS murmur::motion
  SOURCES motion/poly_trajectory.cpp
  PUBLIC_LINK Eigen3::Eigen)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/foundation.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/foundation.cmake)
endif()

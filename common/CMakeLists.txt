# common: the DDS layer and shared infrastructure, and the small pure pieces every process
# shares (geometry/: the cell box, the voxel walk, the seeded generator; sensor/: the pinhole
# camera and the depth image; wire/: the map's wire sizes and half floats).
foreach(part geometry sensor wire)
  add_library(murmur_${part} INTERFACE)
  add_library(murmur::${part} ALIAS murmur_${part})
  target_include_directories(murmur_${part} INTERFACE ${PROJECT_SOURCE_DIR})
  target_link_libraries(murmur_${part} INTERFACE Eigen3::Eigen)
endforeach()

murmur_add_library(murmur_motion ALIAS murmur::motion
  SOURCES motion/poly_trajectory.cpp
  PUBLIC_LINK Eigen3::Eigen)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/foundation.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/foundation.cmake)
endif()

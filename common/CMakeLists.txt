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

murmur_add_library(murmur_recording ALIAS murmur::recording
  SOURCES recording/mcap_writer.cpp recording/mcap_reader.cpp)

include(${CMAKE_CURRENT_SOURCE_DIR}/foundation.cmake)

# The build's version and commit (--version of every executable, summary.json).
add_custom_target(murmur_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
  COMMENT "build commit")
murmur_add_library(murmur_build_info ALIAS murmur::build_info
  SOURCES util/build_info.cpp ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp)
add_dependencies(murmur_build_info murmur_build_commit)
target_compile_definitions(murmur_build_info PRIVATE MURMUR_VERSION="${PROJECT_VERSION}")

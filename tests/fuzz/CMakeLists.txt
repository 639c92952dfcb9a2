# Fuzzing (docs/security.md): the entry points are shared by the libFuzzer harnesses (built only
# with -DMURMUR_FUZZ=ON and clang, see deploy/security/fuzz-all) and by the regression test that
# replays the seed corpus and every input that once crashed, in the normal build.
option(MURMUR_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)

set(MURMUR_FUZZ_ENTRIES
  cdr_clock cdr_ack cdr_depth_frame cdr_trajectory_cmd cdr_map_delta cdr_view_delta cdr_point_delta
  cdr_telemetry scenario_yaml sdf_world mesh_file store_checkpoint)

# The robot's wire decoders and validators are compiled in directly: linking
# murmur::robot_agent_dds would pull the whole mapping and planning stack into the (slow,
# instrumented) fuzz build, and murmur::sharing's map_outbox.cpp does not compile with clang 14
# (a lambda capturing a structured binding, C++20 P1091, clang >= 16).
set(sharing ${PROJECT_SOURCE_DIR}/robot_agent/sharing)
add_library(murmur_fuzz_entries STATIC
  fuzz_entries.cpp
  ${PROJECT_SOURCE_DIR}/robot_agent/dds/map_delta_codec.cpp
  ${PROJECT_SOURCE_DIR}/robot_agent/dds/view_delta_codec.cpp
  ${PROJECT_SOURCE_DIR}/robot_agent/mapping/pipeline/component_quantizer.cpp
  ${sharing}/support_ledger.cpp ${sharing}/store_digest.cpp ${sharing}/team_map_merger.cpp
  ${sharing}/store_checkpoint.cpp)
target_include_directories(murmur_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(murmur_fuzz_entries
  PUBLIC murmur::world_scene murmur::config murmur::dds murmur::msgs Eigen3::Eigen
  PRIVATE murmur::warnings)

if(MURMUR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MURMUR_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  foreach(entry ${MURMUR_FUZZ_ENTRIES})
    add_executable(fuzz_${entry} fuzz_main.cpp)
    target_compile_definitions(fuzz_${entry} PRIVATE MURMUR_FUZZ_ENTRY="${entry}")
    target_link_libraries(fuzz_${entry} PRIVATE murmur_fuzz_entries murmur::warnings)
    target_link_options(fuzz_${entry} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_custom_target(murmur_fuzzers)
  foreach(entry ${MURMUR_FUZZ_ENTRIES})
    add_dependencies(murmur_fuzzers fuzz_${entry})
  endforeach()
endif()

add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE murmur::msgs murmur::sharing murmur::warnings)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(fuzz_make_seeds PROPERTIES EXCLUDE_FROM_ALL TRUE)

murmur_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LINK murmur_fuzz_entries)

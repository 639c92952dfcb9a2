# Mapping (Sec. IV): pure libraries, no DDS, files or clocks.
#   frame/  depth image -> points         em/     fast 3D Gaussian-mixture EM
#   grid/   sliding occupancy grid        gmm/    global GMM store, export, MC ray tracing
#   update/ point novelty, component updates
foreach(part frame em grid gmm update pipeline)
  add_subdirectory(${part})
endforeach()

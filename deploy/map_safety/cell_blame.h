#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/update/mc_ray_tracer.h"

namespace murmur::map_safety {

/// One component's sampled beams through a cell: how many pass it (misses: free there) and
/// how many end in it (hits, in-range components only).
struct CellBlame {
  mapping::GaussianComponent component;
  int misses = 0;
  int hits = 0;
};

/// The components whose sampled beams (McRayTracer::sample with `seed`, as the refill casts
/// them) cross the grid cell of edge resolution_m holding p_W, most misses first (ties by id):
/// who made a cell free. Hits-first protection is not applied (a beam is counted whether or not
/// its batch protects the cell).
std::vector<CellBlame> blameCell(const mapping::GmmStore& store, const mapping::McRayTracer::Config& mc, float resolution_m,
                                 std::uint64_t seed, const Eigen::Vector3d& p_W);

}  // namespace murmur::map_safety

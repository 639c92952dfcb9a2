#pragma once

// Grids and settings the PlanningNode tests share.
#include <cmath>

#include "robot_agent/app/planning_node.h"
#include "tests/support/fibonacci_sphere.h"

namespace murmur::robot_agent::fixtures {

constexpr int kHemisphereBeams = 20000;  // < 0.1 m apart at 2.6 m: every cell crossed

inline mapping::OccupancyGrid::Config gridConfig() {
  mapping::OccupancyGrid::Config c;
  c.size_x_cells = 100;
  c.size_y_cells = 100;
  c.size_z_cells = 40;
  return c;
}

/// Integrates `repeats` no-return beams from `origin` to every point of a sphere of `radius_m`
/// within the half space x >= origin.x - behind_m (a fan of misses).
inline void integrateMisses(mapping::OccupancyGrid& grid, const Eigen::Vector3f& origin, float radius_m, int repeats,
                     float behind_m = 100.0F) {
  for (int r = 0; r < repeats; ++r)
    for (int i = 0; i < kHemisphereBeams; ++i) {
      const Eigen::Vector3f d = testing::fibonacciDirection(i, kHemisphereBeams);  // even directions, no randomness
      if (d.x() * radius_m < -behind_m) continue;
      grid.integrateBeam(origin, origin + radius_m * d, false);
    }
}

inline PlanningSection section(double plan_ahead_s) {
  PlanningSection s;
  s.plan_ahead_s = plan_ahead_s;
  s.trail_free_radius_m = 0.0;           // the trail would differ between the two call times
  s.settle_unresolved = false;           // so would the settled cells
  s.planner.view_library.visit_radius_m = 0.0;  // and the views taken
  s.planner.mcts.iterations = 200;
  s.confirm_with_own_evidence = false;   // these grids are made without frames (OwnEvidence has its own tests)
  return s;
}

}  // namespace murmur::robot_agent::fixtures

#include "robot_agent/planning/trail_retreat.h"

#include <algorithm>
#include <cmath>

namespace murmur::planning {
namespace {

/// Tries this many trail points (newest first, past distance_m) before giving up.
constexpr int kMaxCandidates = 20;

bool chordFree(const GridSnapshot& grid, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, float free_max) {
  const double length_m = (b_W - a_W).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length_m / (0.5 * grid.resolution_m))));
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector3i c = grid.cellOf(a_W + (b_W - a_W) * (static_cast<double>(k) / steps));
    if (!grid.contains(c) || grid.occupancy[static_cast<std::size_t>(grid.linear(c))] > free_max) return false;
  }
  return true;
}

bool chordAccepted(const GridSnapshot& grid, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, float free_max,
                   const ChordConfirmed& confirmed) {
  return chordFree(grid, a_W, b_W, free_max) && (!confirmed || confirmed(a_W, b_W));
}

}  // namespace

motion::PolyTrajectory restToRest(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, double yaw_rad,
                                  double start_s, double duration_s) {
  motion::PolySegment segment;
  segment.duration_s = duration_s;
  const double T = duration_s;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = to_W[axis] - from_W[axis];
    auto& c = segment.coeffs[static_cast<std::size_t>(axis)];
    c[0] = from_W[axis];
    c[3] = 10.0 * d / (T * T * T);
    c[4] = -15.0 * d / (T * T * T * T);
    c[5] = 6.0 * d / (T * T * T * T * T);
  }
  segment.coeffs[3][0] = yaw_rad;
  return motion::PolyTrajectory(start_s, {segment});
}

motion::PolyTrajectory brakeToRest(const motion::FlatState& state, double start_s, double max_acceleration_mps2,
                                   double min_duration_s) {
  const double T = std::max(min_duration_s, 1.5 * state.velocity_mps.norm() / max_acceleration_mps2);
  motion::PolySegment segment;
  segment.duration_s = T;
  for (int axis = 0; axis < 3; ++axis) {
    const double p0 = state.position_m[axis], v0 = state.velocity_mps[axis];
    segment.coeffs[static_cast<std::size_t>(axis)] =
        motion::quinticBoundary(p0, v0, state.acceleration_mps2[axis], p0 + 0.5 * v0 * T, 0.0, 0.0, T);
  }
  segment.coeffs[3] = motion::quinticBoundary(state.yaw_rad, state.yaw_rate_radps, 0.0,
                                              state.yaw_rad + 0.5 * state.yaw_rate_radps * T, 0.0, 0.0, T);
  return motion::PolyTrajectory(start_s, {segment});
}

std::optional<Eigen::Vector3d> trailRetreatTarget(const std::deque<Eigen::Vector3d>& trail_W,
                                                  const Eigen::Vector3d& position_W, const GridSnapshot& grid,
                                                  double distance_m, float free_max_probability,
                                                  const std::vector<Eigen::Vector3d>& avoid_W,
                                                  const ChordConfirmed& confirmed) {
  int tried = 0;
  for (auto it = trail_W.rbegin(); it != trail_W.rend() && tried < kMaxCandidates; ++it) {
    if ((*it - position_W).norm() < distance_m) continue;
    if (std::any_of(avoid_W.begin(), avoid_W.end(), [&](const Eigen::Vector3d& a) { return (*it - a).norm() < distance_m; }))
      continue;
    ++tried;
    if (chordAccepted(grid, position_W, *it, free_max_probability, confirmed)) return *it;
  }
  return std::nullopt;
}

bool chordFollowsTrail(const std::deque<Eigen::Vector3d>& trail_W, const Eigen::Vector3d& from_W,
                       const Eigen::Vector3d& to_W, double tolerance_m) {
  if (trail_W.empty() || tolerance_m <= 0.0) return false;
  const auto distanceToTrail = [&](const Eigen::Vector3d& p) {
    double best = (p - trail_W.front()).norm();
    for (std::size_t i = 1; i < trail_W.size(); ++i) {
      const Eigen::Vector3d& a = trail_W[i - 1];
      const Eigen::Vector3d ab = trail_W[i] - a;
      const double t = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * ab - p).norm());
    }
    return best;
  };
  const int steps = std::max(1, static_cast<int>(std::ceil((to_W - from_W).norm() / tolerance_m)));
  for (int k = 0; k <= steps; ++k)
    if (distanceToTrail(from_W + (to_W - from_W) * (static_cast<double>(k) / steps)) > tolerance_m) return false;
  return true;
}

std::optional<Eigen::Vector3d> contactBackOffTarget(const Eigen::Vector3d& stop_W, const Eigen::Vector3d& direction_W,
                                                    const GridSnapshot& grid, double distance_m,
                                                    float free_max_probability) {
  if (distance_m <= 0.0) return std::nullopt;
  for (const double share : {1.0, 0.75, 0.5})
    if (const Eigen::Vector3d to = stop_W - share * distance_m * direction_W; chordFree(grid, stop_W, to, free_max_probability))
      return to;
  return std::nullopt;
}

}  // namespace murmur::planning

#include "robot_agent/planning/trail_retreat.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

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

std::vector<Eigen::Vector3d> trailRetracePath(const std::deque<Eigen::Vector3d>& trail_W, double length_m, double hop_m,
                                              double tolerance_m) {
  const std::size_t n = trail_W.size();
  if (n < 2 || length_m <= 0.0) return {};
  // Dijkstra over the trail's points from the newest, path length capped at length_m.
  constexpr double kUnreached = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, kUnreached);
  std::vector<std::size_t> previous(n, n);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[n - 1] = 0.0;
  open.push({0.0, n - 1});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    const auto relax = [&](std::size_t j) {
      const double nd = d + (trail_W[j] - trail_W[i]).norm();
      if (nd <= length_m && nd < dist[j]) {
        dist[j] = nd;
        previous[j] = i;
        open.push({nd, j});
      }
    };
    if (i > 0) relax(i - 1);
    if (i + 1 < n) relax(i + 1);
    for (std::size_t j = 0; j < n; ++j)
      if (j + 1 != i && j != i && j != i + 1 && (trail_W[j] - trail_W[i]).norm() <= hop_m) relax(j);
  }
  // The oldest point reached; the newest point's own neighbourhood does not count as a way back.
  std::size_t target = n;
  for (std::size_t j = 0; j < n && target == n; ++j)
    if (dist[j] < kUnreached && (trail_W[j] - trail_W[n - 1]).norm() > tolerance_m) target = j;
  if (target == n) return {};
  std::vector<Eigen::Vector3d> path;
  for (std::size_t j = target; j != n; j = previous[j]) path.push_back(trail_W[j]);
  std::reverse(path.begin(), path.end());  // newest first
  // Thin: from each kept point, extend the chord point by point while it still retraces the
  // trail (an edge of the path always does: a flown segment, or a hop within 2 tolerance_m).
  std::vector<Eigen::Vector3d> thinned{path.front()};
  std::size_t from = 0;
  while (from + 1 < path.size()) {
    std::size_t next = from + 1;
    while (next + 1 < path.size() && chordFollowsTrail(trail_W, path[from], path[next + 1], tolerance_m)) ++next;
    thinned.push_back(path[next]);
    from = next;
  }
  return thinned;
}

motion::PolyTrajectory restToRestPath(const std::vector<Eigen::Vector3d>& waypoints_W, double yaw_rad, double start_s,
                                      double peak_speed_mps, double min_segment_s) {
  std::vector<motion::PolySegment> segments;
  for (std::size_t i = 1; i < waypoints_W.size(); ++i) {
    const double d = (waypoints_W[i] - waypoints_W[i - 1]).norm();
    const double T = std::max(min_segment_s, 1.875 * d / peak_speed_mps);
    segments.push_back(restToRest(waypoints_W[i - 1], waypoints_W[i], yaw_rad, 0.0, T).segments().front());
  }
  return motion::PolyTrajectory(start_s, std::move(segments));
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

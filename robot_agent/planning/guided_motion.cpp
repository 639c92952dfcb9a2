#include "robot_agent/planning/guided_motion.h"

#include <algorithm>
#include <cmath>

namespace murmur::planning {
namespace {

constexpr double kSlowMps = 0.05;  // below this horizontal speed the heading check does not apply

}  // namespace

void GuidedMotion::Config::validate(config::Issues& issues) const {
  for (const double v : end_speeds_mps) issues.check(v > 0.0, "end_speeds_mps", "each must be > 0");
  issues.check(max_heading_offset_rad > 0.0 && max_heading_offset_rad < M_PI / 2, "max_heading_offset_rad",
               "must be in (0, pi/2)");
  issues.check(smoothing_m > 0.0, "smoothing_m", "must be > 0");
  issues.check(min_length_m >= 0.0, "min_length_m", "must be >= 0");
  issues.check(camera_check_samples >= 2, "camera_check_samples", "must be >= 2");
}

std::vector<Eigen::Vector3d> descentPath(const DistanceField& field, const Eigen::Vector3d& p_W, double length_m) {
  std::vector<Eigen::Vector3d> path{p_W};
  const GridSnapshot& g = field.geometry();
  const std::optional<std::int64_t> start = g.indexOf(p_W);
  if (!start || !std::isfinite(field.distanceAt(*start))) return path;
  Eigen::Vector3i c = g.unlinear(*start);
  double value = field.distanceAt(*start);
  double travelled = 0.0;
  while (travelled < length_m) {
    double best_slope = 0.0;
    Eigen::Vector3i best = c;
    double best_value = value;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          if (n == c || !g.contains(n)) continue;
          const double v = field.distanceAt(g.linear(n));
          if (!(v < value)) continue;
          const double slope = (value - v) / (Eigen::Vector3d(dx, dy, dz).norm() * g.resolution_m);
          if (slope > best_slope) {
            best_slope = slope;
            best = n;
            best_value = v;
          }
        }
    if (best == c) break;  // a source (or a flat spot): nowhere lower
    const Eigen::Vector3d q = g.cellCenter_W(best);
    travelled += (q - path.back()).norm();
    path.push_back(q);
    c = best;
    value = best_value;
  }
  return path;
}

std::optional<motion::PolySegment> GuidedMotion::segment(const DistanceField& field, const motion::FlatState& start,
                                                         int g, PrimitiveEnding ending) const {
  const double tau = primitives_.config().duration_s;
  const bool stop = ending == PrimitiveEnding::kStop;
  const double v_end = config_.end_speeds_mps[static_cast<std::size_t>(g)];
  const double v0 = start.velocity_mps.norm();
  // Moving on: the mean of the start's and the end speed times the duration. Stopping: half
  // the larger of the two (a steady stop from v0 covers v0 tau / 2; from rest, v_end is the
  // speed the move peaks near).
  const double length = stop ? 0.5 * std::max(v0, v_end) * tau : 0.5 * (v0 + v_end) * tau;
  const std::vector<Eigen::Vector3d> path = descentPath(field, start.position_m, length);
  // The point at `length` along the path (its end if shorter) and the chord behind it.
  double along = 0.0;
  Eigen::Vector3d end = path.front();
  std::size_t last = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double step = (path[i] - path[i - 1]).norm();
    if (along + step >= length) {
      end = path[i - 1] + (path[i] - path[i - 1]) * ((length - along) / step);
      along = length;
      last = i;
      break;
    }
    along += step;
    end = path[i];
    last = i;
  }
  if (along < config_.min_length_m) return std::nullopt;
  Eigen::Vector3d behind = path.front();
  double back = 0.0;
  for (std::size_t i = last; i > 0; --i) {
    const Eigen::Vector3d& from = i == last ? end : path[i];
    back += (from - path[i - 1]).norm();
    behind = path[i - 1];
    if (back >= config_.smoothing_m) break;
  }
  Eigen::Vector3d dir = end - behind;
  if (dir.head<2>().norm() < 1e-6) return std::nullopt;  // straight up or down: not where the camera looks
  dir.normalize();
  if (std::abs(dir.z()) > primitives_.config().max_climb_slope * dir.head<2>().norm()) return std::nullopt;

  motion::PolySegment seg;
  seg.duration_s = tau;
  const double heading = std::atan2(dir.y(), dir.x());
  const double yaw1 = start.yaw_rad + std::remainder(heading - start.yaw_rad, 2.0 * M_PI);
  seg.coeffs[3] = motion::quinticBoundary(start.yaw_rad, start.yaw_rate_radps, 0.0, yaw1, 0.0, 0.0, tau);
  const Eigen::Vector3d v1 = stop ? Eigen::Vector3d::Zero() : Eigen::Vector3d(v_end * dir);
  for (int axis = 0; axis < 3; ++axis)
    seg.coeffs[static_cast<std::size_t>(axis)] = motion::quinticBoundary(
        start.position_m[axis], start.velocity_mps[axis], start.acceleration_mps2[axis], end[axis], v1[axis], 0.0, tau);
  if (!primitives_.withinLimits(seg)) return std::nullopt;
  // Fly where the camera looks: horizontally within the heading offset, vertically within the
  // primitives' climb slope.
  const double slope = primitives_.config().max_climb_slope;
  for (int i = 0; i <= config_.camera_check_samples; ++i) {
    const motion::FlatState s = seg.evaluate(tau * i / config_.camera_check_samples);
    const double horizontal = s.velocity_mps.head<2>().norm();
    if (std::abs(s.velocity_mps.z()) > slope * horizontal + kSlowMps) return std::nullopt;
    if (horizontal < kSlowMps) continue;
    const double course = std::atan2(s.velocity_mps.y(), s.velocity_mps.x());
    if (std::abs(std::remainder(course - s.yaw_rad, 2.0 * M_PI)) > config_.max_heading_offset_rad) return std::nullopt;
  }
  return seg;
}

}  // namespace murmur::planning

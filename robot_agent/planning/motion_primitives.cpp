#include "robot_agent/planning/motion_primitives.h"

#include <cassert>
#include <cmath>
#include <utility>

namespace murmur::planning {
namespace {

constexpr int kNominalIntervals = 16;  // Simpson intervals for the nominal displacement (even)
constexpr double kSlopeTolerance = 1e-9;  // m/s: a climb exactly at the slope is allowed

// The climb-slope rule: an action may climb or descend only this steeply against its forward speed.
bool withinSlope(double climb_mps, double forward_mps, double max_slope) {
  return std::abs(climb_mps) <= max_slope * forward_mps + kSlopeTolerance;
}

double evalPoly(const motion::PolySegment::Coeffs& c, double t) {
  double p = 0.0;
  for (int k = motion::PolySegment::kCoeffs - 1; k >= 0; --k) p = p * t + c[static_cast<std::size_t>(k)];
  return p;
}

}  // namespace

void MotionPrimitiveLibrary::Config::validate(config::Issues& issues) const {
  issues.check(duration_s > 0.0, "duration_s", "must be > 0");
  issues.check(!forward_speeds_mps.empty(), "forward_speeds_mps", "must not be empty");
  issues.check(!yaw_rates_radps.empty(), "yaw_rates_radps", "must not be empty");
  issues.check(!climb_rates_mps.empty(), "climb_rates_mps", "must not be empty");
  for (double s : forward_speeds_mps) issues.check(s >= 0.0 && s <= max_speed_mps, "forward_speeds_mps", "each must be in [0, max_speed_mps]");
  for (double w : yaw_rates_radps) issues.check(std::abs(w) <= max_yaw_rate_radps, "yaw_rates_radps", "each must be within +-max_yaw_rate_radps");
  for (double c : climb_rates_mps) issues.check(std::abs(c) <= max_speed_mps, "climb_rates_mps", "each must be within +-max_speed_mps");
  issues.check(max_climb_slope >= 0.0, "max_climb_slope", "must be >= 0");
  bool any_action = false;
  for (double s : forward_speeds_mps)
    for (double c : climb_rates_mps) any_action = any_action || withinSlope(c, s, max_climb_slope);
  issues.check(any_action, "climb_rates_mps",
               "no climb rate is within max_climb_slope x a forward speed: include 0 or a faster forward speed");
  issues.check(max_speed_mps > 0.0, "max_speed_mps", "must be > 0");
  issues.check(max_acceleration_mps2 > 0.0, "max_acceleration_mps2", "must be > 0");
  issues.check(max_yaw_rate_radps > 0.0, "max_yaw_rate_radps", "must be > 0");
  issues.check(limit_check_samples >= 2, "limit_check_samples", "must be >= 2");
  issues.check(limit_margin >= 0.0 && limit_margin < 0.5, "limit_margin", "must be in [0, 0.5)");
}

MotionPrimitiveLibrary::MotionPrimitiveLibrary(Config config) : config_(std::move(config)) {
  for (double s : config_.forward_speeds_mps)
    for (double w : config_.yaw_rates_radps)
      for (double c : config_.climb_rates_mps)
        if (withinSlope(c, s, config_.max_climb_slope)) actions_.push_back({s, w, c});
}

std::optional<motion::PolySegment> MotionPrimitiveLibrary::segment(const motion::FlatState& start, int a,
                                                                   PrimitiveEnding ending) const {
  assert(a >= 0 && a < size());
  const PrimitiveAction& act = action(a);
  const double tau = config_.duration_s;
  const bool stop = ending == PrimitiveEnding::kStop;

  motion::PolySegment seg;
  seg.duration_s = tau;
  // Yaw: turn by rate * tau, ending at the action's yaw rate (or at rest), zero yaw acceleration
  // at both ends so joins are smooth in yaw too.
  const double yaw1 = start.yaw_rad + act.yaw_rate_radps * tau;
  const double yaw_rate1 = stop ? 0.0 : act.yaw_rate_radps;
  seg.coeffs[3] = motion::quinticBoundary(start.yaw_rad, start.yaw_rate_radps, 0.0, yaw1, yaw_rate1, 0.0, tau);

  // Nominal motion: speed along the heading ramps linearly from the start speed to the target,
  // heading follows the yaw polynomial, vertical speed ramps linearly. Its end point is the
  // boundary value of the quintic; for a steady start it is the exact constant-rate arc.
  const double speed0 = start.velocity_mps.x() * std::cos(start.yaw_rad) + start.velocity_mps.y() * std::sin(start.yaw_rad);
  const double speed1 = stop ? 0.0 : act.forward_speed_mps;
  const double climb0 = start.velocity_mps.z();
  const double climb1 = stop ? 0.0 : act.climb_rate_mps;
  Eigen::Vector2d disp_xy = Eigen::Vector2d::Zero();
  const double h = tau / kNominalIntervals;
  for (int i = 0; i <= kNominalIntervals; ++i) {
    const double t = i * h;
    const double weight = (i == 0 || i == kNominalIntervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const double speed = speed0 + (speed1 - speed0) * t / tau;
    const double yaw = evalPoly(seg.coeffs[3], t);
    disp_xy += weight * speed * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  }
  disp_xy *= h / 3.0;
  const Eigen::Vector3d p1 = start.position_m + Eigen::Vector3d(disp_xy.x(), disp_xy.y(), 0.5 * (climb0 + climb1) * tau);
  const Eigen::Vector3d dir1(std::cos(yaw1), std::sin(yaw1), 0.0);
  const Eigen::Vector3d left1(-std::sin(yaw1), std::cos(yaw1), 0.0);
  const Eigen::Vector3d v1 = speed1 * dir1 + Eigen::Vector3d(0.0, 0.0, climb1);
  // Steady-state acceleration of the action: centripetal only; at rest none.
  const Eigen::Vector3d a1 = stop ? Eigen::Vector3d::Zero() : Eigen::Vector3d(speed1 * yaw_rate1 * left1);
  for (int axis = 0; axis < 3; ++axis) {
    seg.coeffs[static_cast<std::size_t>(axis)] =
        motion::quinticBoundary(start.position_m[axis], start.velocity_mps[axis], start.acceleration_mps2[axis],
                                p1[axis], v1[axis], a1[axis], tau);
  }
  if (!withinLimits(seg)) return std::nullopt;
  return seg;
}

bool MotionPrimitiveLibrary::withinLimits(const motion::PolySegment& seg) const {
  const double scale = 1.0 - config_.limit_margin;
  const double v_max = config_.max_speed_mps * scale;
  const double a_max = config_.max_acceleration_mps2 * scale;
  const double w_max = config_.max_yaw_rate_radps * scale;
  const int n = config_.limit_check_samples;
  for (int i = 0; i <= n; ++i) {
    const motion::FlatState s = seg.evaluate(seg.duration_s * i / n);
    if (s.velocity_mps.squaredNorm() > v_max * v_max) return false;
    if (s.acceleration_mps2.squaredNorm() > a_max * a_max) return false;
    if (std::abs(s.yaw_rate_radps) > w_max) return false;
  }
  return true;
}

motion::FlatState restState(const Eigen::Vector3d& p_W, double yaw_rad) {
  motion::FlatState s;
  s.position_m = p_W;
  s.yaw_rad = yaw_rad;
  return s;
}

}  // namespace murmur::planning

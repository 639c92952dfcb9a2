#include "common/motion/poly_trajectory.h"

#include <algorithm>
#include <cassert>

namespace murmur::motion {
namespace {

struct AxisValue {
  double p, v, a;
};

AxisValue evalAxis(const PolySegment::Coeffs& c, double t) {
  // Horner's scheme for value and the first two derivatives.
  double p = 0.0, v = 0.0, a = 0.0;
  for (int k = PolySegment::kCoeffs - 1; k >= 0; --k) {
    a = a * t + 2.0 * v;
    v = v * t + p;
    p = p * t + c[static_cast<std::size_t>(k)];
  }
  return {p, v, a};
}

}  // namespace

FlatState PolySegment::evaluate(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_s);
  FlatState s;
  for (int axis = 0; axis < 3; ++axis) {
    const AxisValue v = evalAxis(coeffs[static_cast<std::size_t>(axis)], t);
    s.position_m[axis] = v.p;
    s.velocity_mps[axis] = v.v;
    s.acceleration_mps2[axis] = v.a;
  }
  const AxisValue yaw = evalAxis(coeffs[3], t);
  s.yaw_rad = yaw.p;
  s.yaw_rate_radps = yaw.v;
  return s;
}

PolyTrajectory::PolyTrajectory(double start_time_s, std::vector<PolySegment> segments)
    : start_time_s_(start_time_s), end_time_s_(start_time_s), segments_(std::move(segments)) {
  for (const PolySegment& seg : segments_) {
    assert(seg.duration_s >= 0.0);
    end_time_s_ += seg.duration_s;
  }
}

std::optional<FlatState> PolyTrajectory::evaluate(double t_s) const {
  if (segments_.empty()) return std::nullopt;
  if (t_s <= start_time_s_) return segments_.front().evaluate(0.0);
  double t0 = start_time_s_;
  for (const PolySegment& seg : segments_) {
    if (t_s <= t0 + seg.duration_s) return seg.evaluate(t_s - t0);
    t0 += seg.duration_s;
  }
  FlatState end = segments_.back().evaluate(segments_.back().duration_s);
  end.velocity_mps.setZero();
  end.acceleration_mps2.setZero();
  end.yaw_rate_radps = 0.0;
  return end;
}

PolySegment::Coeffs quinticBoundary(double p0, double v0, double a0, double p1, double v1, double a1, double duration_s) {
  assert(duration_s > 0.0);
  const double T = duration_s, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  // Standard closed form of the minimum-jerk boundary value problem.
  const double c0 = p0, c1 = v0, c2 = 0.5 * a0;
  const double dp = p1 - (c0 + c1 * T + c2 * T2);
  const double dv = v1 - (c1 + 2.0 * c2 * T);
  const double da = a1 - 2.0 * c2;
  const double c3 = (10.0 * dp - 4.0 * dv * T + 0.5 * da * T2) / T3;
  const double c4 = (-15.0 * dp + 7.0 * dv * T - da * T2) / T4;
  const double c5 = (6.0 * dp - 3.0 * dv * T + 0.5 * da * T2) / T5;
  return {c0, c1, c2, c3, c4, c5};
}

}  // namespace murmur::motion

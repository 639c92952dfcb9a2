#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace murmur::motion {

/// Full kinematic state of a flat-output quadrotor at one instant (frame W, SI units).
struct FlatState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

/// One polynomial segment: for t in [0, duration_s], axis(t) = sum_k coeffs[axis][k] t^k.
/// Axes are x, y, z (metres, frame W) and yaw (radians). Quintic at most.
struct PolySegment {
  static constexpr int kCoeffs = 6;
  using Coeffs = std::array<double, kCoeffs>;

  double duration_s = 0.0;
  std::array<Coeffs, 4> coeffs{};  ///< [x, y, z, yaw], lowest order first

  /// State at local time t (clamped to [0, duration_s]).
  FlatState evaluate(double t_s) const;
};

/// A chain of segments starting at start_time_s (simulated seconds). Pure value type.
class PolyTrajectory {
 public:
  PolyTrajectory() = default;
  PolyTrajectory(double start_time_s, std::vector<PolySegment> segments);

  /// State at absolute time t. Before the start: the start state; after the end: the end
  /// state held with zero velocity (a finished trajectory hovers). Empty: std::nullopt.
  std::optional<FlatState> evaluate(double t_s) const;

  double startTime() const { return start_time_s_; }
  double endTime() const { return end_time_s_; }
  double duration() const { return end_time_s_ - start_time_s_; }
  const std::vector<PolySegment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }

 private:
  double start_time_s_ = 0.0;
  double end_time_s_ = 0.0;
  std::vector<PolySegment> segments_;
};

/// Quintic polynomial on [0, T] matching position, velocity and acceleration at both ends.
PolySegment::Coeffs quinticBoundary(double p0, double v0, double a0, double p1, double v1, double a1, double duration_s);

}  // namespace murmur::motion

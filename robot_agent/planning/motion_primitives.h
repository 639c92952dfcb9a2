#pragma once

#include <optional>
#include <vector>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"

namespace murmur::planning {

/// One action of the kinematic quadrotor (Sec. V-B): held for the library's duration.
struct PrimitiveAction {
  double forward_speed_mps = 0.0;  ///< target horizontal speed along the heading
  double yaw_rate_radps = 0.0;     ///< yaw change per second (the segment turns by rate * tau)
  double climb_rate_mps = 0.0;     ///< target vertical speed, + up
};

/// How a primitive ends: still moving with the action's steady velocity, or at rest (the last
/// action of every plan, Sec. V-B).
enum class PrimitiveEnding { kMoving, kStop };

/// Library of motion primitives = forward speed x yaw rate x climb rate, each realised as one
/// quintic PolySegment from the current flat state, so plans are continuous in position,
/// velocity and acceleration (and yaw, yaw rate) at joins. Pure and thread-safe after
/// construction.
class MotionPrimitiveLibrary {
 public:
  struct Config {
    double duration_s = 1.5;                              ///< tau, duration of every primitive
    std::vector<double> forward_speeds_mps{0.0, 0.5, 1.0};  ///< the actions' target speeds along the heading
    std::vector<double> yaw_rates_radps{-0.5, 0.0, 0.5};    ///< the actions' yaw rates
    std::vector<double> climb_rates_mps{-0.3, 0.0, 0.3};    ///< the actions' climb rates (+ up)
    /// Fly where the camera looks: an action may climb or descend only while moving forward,
    /// |climb rate| <= max_climb_slope x forward speed (0.6: 31 deg, inside the default camera's
    /// +-36.9 deg vertical field of view). A robot that rises or sinks in place flies into cells
    /// its forward camera has never seen from that side. The planner checks it against its
    /// camera.
    double max_climb_slope = 0.6;
    double max_speed_mps = 1.5;          ///< bound on |velocity| (3D) along every segment
    double max_acceleration_mps2 = 2.0;  ///< bound on |acceleration| (3D)
    double max_yaw_rate_radps = 1.0;     ///< bound on |yaw rate|
    int limit_check_samples = 32;        ///< samples per segment when checking the bounds
    double limit_margin = 0.01;          ///< bounds are checked at (1 - margin) x the limit

    template <class V>
    void visitFields(V& v) {
      v("duration_s", duration_s);
      v("forward_speeds_mps", forward_speeds_mps);
      v("yaw_rates_radps", yaw_rates_radps);
      v("climb_rates_mps", climb_rates_mps);
      v("max_climb_slope", max_climb_slope);
      v("max_speed_mps", max_speed_mps);
      v("max_acceleration_mps2", max_acceleration_mps2);
      v("max_yaw_rate_radps", max_yaw_rate_radps);
      v("limit_check_samples", limit_check_samples);
      v("limit_margin", limit_margin);
    }
    void validate(config::Issues& issues) const;
  };

  /// Builds the action set: the cartesian product (climb fastest) less the actions whose climb
  /// rate is steeper than max_climb_slope allows at their forward speed. Config must be valid.
  explicit MotionPrimitiveLibrary(Config config);

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// Number of actions.
  int size() const { return static_cast<int>(actions_.size()); }
  /// Action number `a` in [0, size()).
  const PrimitiveAction& action(int a) const { return actions_[static_cast<std::size_t>(a)]; }

  /// Segment of action `a` from `start` (frame W), or std::nullopt if it would break a bound.
  /// `start` must have its horizontal velocity along its yaw (true at rest and at the end of
  /// every segment of this library) and zero yaw acceleration.
  std::optional<motion::PolySegment> segment(const motion::FlatState& start, int a, PrimitiveEnding ending) const;

  /// True if the sampled velocity, acceleration and yaw rate of `seg` respect the bounds.
  bool withinLimits(const motion::PolySegment& seg) const;

 private:
  Config config_;
  std::vector<PrimitiveAction> actions_;
};

/// Flat state at rest at a position and yaw.
motion::FlatState restState(const Eigen::Vector3d& p_W, double yaw_rad);

}  // namespace murmur::planning

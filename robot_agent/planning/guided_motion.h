#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"
#include "robot_agent/planning/distance_field.h"
#include "robot_agent/planning/motion_primitives.h"

namespace murmur::planning {

/// Actions that follow the distance field down to its sources (views, roadmap nodes) beside
/// the motion primitives: through a door or along a winding tunnel no arc of the primitive set
/// stays in the free band for a whole action, while the field's path of steepest descent does
/// (it runs over the safe set). One quintic segment per action, from the start's state to the
/// path's point at the action's length, arriving along the path (or at rest); its samples are
/// checked like a primitive's (limits, then the safe set by the caller) and it must fly where
/// the camera looks. Pure and thread-safe.
class GuidedMotion {
 public:
  struct Config {
    /// Speeds at the end of each guided action (one action per entry; empty, the default:
    /// none). The path length is the mean of the start's and this speed times the action's
    /// duration. Off by default: in a 10 x 10 m room and the procedural office the robots with
    /// them chased the nearest view along known space and finished later (docs/planning.md).
    std::vector<double> end_speeds_mps{};
    /// The horizontal velocity keeps within this of the heading (the camera's half field of
    /// view is 45 degrees): a guided action flies where the robot looks.
    double max_heading_offset_rad = 0.6;
    double smoothing_m = 0.6;      ///< the arrival direction is the path's chord over this last stretch
    double min_length_m = 0.2;     ///< a shorter way to a source is no action (already there)
    int camera_check_samples = 16;  ///< samples of the heading and climb checks

    template <class V>
    void visitFields(V& v) {
      v("end_speeds_mps", end_speeds_mps);
      v("max_heading_offset_rad", max_heading_offset_rad);
      v("smoothing_m", smoothing_m);
      v("min_length_m", min_length_m);
      v("camera_check_samples", camera_check_samples);
    }
    void validate(config::Issues& issues) const;
  };

  GuidedMotion(Config config, const MotionPrimitiveLibrary& primitives) : config_(std::move(config)), primitives_(primitives) {}

  const Config& config() const { return config_; }
  /// Number of guided actions.
  int size() const { return static_cast<int>(config_.end_speeds_mps.size()); }
  /// Segment of guided action `g` from `start` down `field`, or std::nullopt (no descent from
  /// here, a bound broken, or flying where the camera does not look).
  std::optional<motion::PolySegment> segment(const DistanceField& field, const motion::FlatState& start, int g,
                                             PrimitiveEnding ending) const;

 private:
  Config config_;
  const MotionPrimitiveLibrary& primitives_;
};

/// The path of steepest descent of `field` from p_W (26-connected steps between cell centres,
/// each to the neighbour with the largest drop per metre), up to length_m long or until no
/// neighbour is lower. The first point is p_W.
std::vector<Eigen::Vector3d> descentPath(const DistanceField& field, const Eigen::Vector3d& p_W, double length_m);

}  // namespace murmur::planning

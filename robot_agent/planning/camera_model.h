#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "common/sensor/pinhole_camera.h"

namespace murmur::planning {

/// Pose of a view: camera position and heading in W (forward-facing camera, level, Sec. VI).
struct ViewPose {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

/// The camera (sensor::PinholeCamera with a centred principal point and square pixels, level
/// and forward-facing) reduced to the subsampled beams the information reward traces. Body
/// frame B: x forward, y left, z up. Pure value type.
class CameraModel {
 public:
  struct Config {
    int width_px = 320;   ///< image width the beams are spread over
    int height_px = 240;  ///< image height
    double horizontal_fov_rad = 1.5707963267948966;  ///< square pixels: vertical fov follows
    double max_range_m = 5.0;  ///< beams end here (no return beyond)
    int beam_stride_px = 32;  ///< one beam every stride pixels in u and v (centred): 10 x 8 beams

    template <class V>
    void visitFields(V& v) {
      v("width_px", width_px);
      v("height_px", height_px);
      v("horizontal_fov_rad", horizontal_fov_rad);
      v("max_range_m", max_range_m);
      v("beam_stride_px", beam_stride_px);
    }
    void validate(config::Issues& issues) const;
  };

  /// Precomputes the beam directions of a valid Config.
  explicit CameraModel(Config config);

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// Unit beam directions in B.
  const std::vector<Eigen::Vector3d>& directions_B() const { return directions_B_; }
  /// Number of subsampled beams.
  int beamCount() const { return static_cast<int>(directions_B_.size()); }

 private:
  Config config_;
  std::vector<Eigen::Vector3d> directions_B_;
};

}  // namespace murmur::planning

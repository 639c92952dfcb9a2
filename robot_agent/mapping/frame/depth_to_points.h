#pragma once

#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "common/sensor/depth_image.h"
#include "robot_agent/mapping/frame/point_cloud.h"

namespace murmur::mapping {

/// Converts a depth image into points in W (Sec. IV-A): returns become in-range points, pixels
/// with no return become no-return beams ending at max_range_m along their ray (free-space
/// evidence up to max range). Pure; no allocation per point once the cloud has grown.
class DepthToPoints {
 public:
  struct Config {
    int pixel_stride = 1;        ///< use every n-th pixel in u and v (1 = all pixels)
    bool keep_no_return = true;  ///< emit no-return beams as points at max range
    float min_depth_m = 0.0F;    ///< returns with z below this are dropped (e.g. the robot's own body)

    template <class V>
    void visitFields(V& v) {
      v("pixel_stride", pixel_stride);
      v("keep_no_return", keep_no_return);
      v("min_depth_m", min_depth_m);
    }
    void validate(murmur::config::Issues& issues) const {
      issues.check(pixel_stride >= 1, "pixel_stride", "must be >= 1");
      issues.check(min_depth_m >= 0.0F, "min_depth_m", "must be >= 0");
    }
  };

  /// Outcome of a conversion.
  enum class Status { kOk, kBadFrame };

  /// Default config.
  DepthToPoints() = default;
  /// Takes a validated config.
  explicit DepthToPoints(const Config& config) : config_(config) {}

  /// Fills cloud (cleared first) from `image`, in single precision (intrinsics and pose rounded
  /// to float, as they travel). kBadFrame (cloud left empty) if the image is not valid
  /// (sensor::DepthImage::valid).
  Status convert(const sensor::DepthImage& image, PointCloud& cloud) const;

  /// The config in use.
  const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace murmur::mapping

#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "robot_agent/mapping/frame/point_cloud.h"
#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping {

/// Initial mixture for EM: the points are cut into `count` groups of (almost) equal size by
/// recursive median bisection along the wider axis, in pixel space (adaptive image tiles) when
/// pixels are given, else in 3D; each group gives one component (its mean, its covariance with
/// floored eigenvalues, support = its size). Deterministic. Reuses its buffers; not thread-safe.
class MedianSplitInitialiser {
 public:
  /// Fills components (cleared first) with `count` (>= 1, <= points.size()) components.
  /// pixels: empty, or one per point. All points must be finite.
  void initialise(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels, int count,
                  double covariance_floor_m2, std::vector<GaussianComponent>& components);

 private:
  struct Item {  // permuted in place: contiguous, no index indirection
    Eigen::Vector3f p;
    float u = 0.0F;  // pixel coordinates (pixel mode only)
    float v = 0.0F;
  };
  void split(std::size_t begin, std::size_t end, int count, bool pixel_mode);

  std::vector<Item> items_;
  std::vector<std::pair<std::size_t, std::size_t>> ranges_;
};

}  // namespace murmur::mapping

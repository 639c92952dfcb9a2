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
/// floored eigenvalues, support = its size). With a thickness bound, a group thicker than it
/// (its covariance's smallest standard deviation: points at two depths, e.g. a bar and the wall
/// behind it) is then cut in two along that thinnest axis where that leaves the least spread
/// along it (at the gap between the two depths, if there is one), again and again, until
/// every group is thin or too small to halve. Deterministic. Reuses its buffers; not
/// thread-safe.
class MedianSplitInitialiser {
 public:
  /// How thick a group may be: max_thickness_m (0: no bound), and the fewest points a half
  /// may have (a group of fewer than 2 x min_half_points is never cut for thickness).
  struct ThicknessBound {
    double max_thickness_m = 0.0;
    std::size_t min_half_points = 8;
  };

  /// Fills components (cleared first) with `count` (>= 1, <= points.size()) components, or
  /// more under a thickness bound. pixels: empty, or one per point. All points must be finite.
  void initialise(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels, int count,
                  double covariance_floor_m2, std::vector<GaussianComponent>& components,
                  const ThicknessBound& bound);

 private:
  struct Item {  // permuted in place: contiguous, no index indirection
    Eigen::Vector3f p;
    float u = 0.0F;  // pixel coordinates (pixel mode only)
    float v = 0.0F;
  };
  void split(std::size_t begin, std::size_t end, int count, bool pixel_mode);
  /// Mean and covariance (unfloored) of items_[begin, end).
  std::pair<Eigen::Vector3d, Eigen::Matrix3d> moments(std::size_t begin, std::size_t end) const;
  /// Sorts items_[begin, end) along `axis` and returns the cut (from begin, each side at least
  /// min_half) that leaves the least squared spread along it on both sides.
  std::size_t bestCut(std::size_t begin, std::size_t end, const Eigen::Vector3d& axis, const Eigen::Vector3d& centre,
                      std::size_t min_half);
  /// Cuts ranges_ that are thicker than the bound until none is (ranges_ keeps its order of
  /// discovery: deterministic).
  void thin(const ThicknessBound& bound);

  std::vector<Item> items_;
  std::vector<std::pair<std::size_t, std::size_t>> ranges_;
  std::vector<std::pair<std::size_t, std::size_t>> pending_;  // thin()'s stack of ranges still to test
  std::vector<std::pair<double, Item>> keyed_;              // bestCut's items with their depth along the axis
  std::vector<std::pair<double, double>> prefix_;           // bestCut's prefix sums along the axis
};

}  // namespace murmur::mapping

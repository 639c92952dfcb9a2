#include "robot_agent/mapping/em/median_split_initialiser.h"

#include <algorithm>
#include <cassert>
#include <limits>

#include "robot_agent/mapping/em/gaussian_math.h"

namespace murmur::mapping {

void MedianSplitInitialiser::split(std::size_t begin, std::size_t end, int count, bool pixel_mode) {
  if (count <= 1) {
    ranges_.emplace_back(begin, end);
    return;
  }
  // Widest axis of the node's bounding box (one pass for all axes).
  Eigen::Array<float, 5, 1> lo = Eigen::Array<float, 5, 1>::Constant(std::numeric_limits<float>::max());
  Eigen::Array<float, 5, 1> hi = Eigen::Array<float, 5, 1>::Constant(std::numeric_limits<float>::lowest());
  for (std::size_t k = begin; k < end; ++k) {
    const Item& it = items_[k];
    Eigen::Array<float, 5, 1> x;
    x << it.p.x(), it.p.y(), it.p.z(), it.u, it.v;
    lo = lo.min(x);
    hi = hi.max(x);
  }
  const Eigen::Array<float, 5, 1> extent = hi - lo;
  int axis = 0;
  if (pixel_mode) {
    axis = extent[4] > extent[3] ? 4 : 3;
  } else {
    extent.head<3>().maxCoeff(&axis);
  }
  const int left = count / 2;
  const std::size_t mid = begin + (end - begin) * static_cast<std::size_t>(left) / static_cast<std::size_t>(count);
  const auto at = [&](std::size_t k) { return items_.begin() + static_cast<std::ptrdiff_t>(k); };
  const auto key = [axis](const Item& it) { return axis < 3 ? it.p[axis] : (axis == 3 ? it.u : it.v); };
  std::nth_element(at(begin), at(mid), at(end), [&](const Item& a, const Item& b) { return key(a) < key(b); });
  split(begin, mid, left, pixel_mode);
  split(mid, end, count - left, pixel_mode);
}

void MedianSplitInitialiser::initialise(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                                        int count, double covariance_floor_m2,
                                        std::vector<GaussianComponent>& components) {
  components.clear();
  const std::size_t n = points_W.size();
  if (n == 0 || count < 1) return;
  assert(static_cast<std::size_t>(count) <= n);
  items_.resize(n);
  const bool pixel_mode = pixels.size() == n;
  for (std::size_t i = 0; i < n; ++i) {
    items_[i].p = points_W[i];
    items_[i].u = pixel_mode ? static_cast<float>(pixels[i].u) : 0.0F;
    items_[i].v = pixel_mode ? static_cast<float>(pixels[i].v) : 0.0F;
  }
  ranges_.clear();
  split(0, n, count, pixel_mode);

  components.reserve(ranges_.size());
  for (const auto& [begin, end] : ranges_) {
    // Two passes in double (mean, then centred scatter): exact enough far from the origin.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = begin; k < end; ++k) mean += items_[k].p.cast<double>();
    const double size = static_cast<double>(end - begin);
    mean /= size;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (std::size_t k = begin; k < end; ++k) {
      const Eigen::Vector3d d = items_[k].p.cast<double>() - mean;
      scatter.noalias() += d * d.transpose();
    }
    const FlooredGaussian g = floorCovariance(scatter / size, covariance_floor_m2);
    GaussianComponent c;
    c.origin_W = Eigen::Vector3f::Zero();  // set by the fitter
    c.support = static_cast<float>(size);
    c.mean_W = mean.cast<float>();
    c.covariance = g.covariance.cast<float>();
    components.push_back(c);
  }
}

}  // namespace murmur::mapping

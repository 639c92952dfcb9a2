#include "robot_agent/mapping/em/median_split_initialiser.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <numeric>

#include "robot_agent/mapping/em/gaussian_math.h"

namespace murmur::mapping {

template <class Key>
void MedianSplitInitialiser::split(std::size_t begin, std::size_t end, int count, int dims, const Key& key) {
  if (count <= 1) {
    ranges_.emplace_back(begin, end);
    return;
  }
  int axis = 0;
  float widest = -1.0F;
  for (int d = 0; d < dims; ++d) {
    float lo = std::numeric_limits<float>::max();
    float hi = std::numeric_limits<float>::lowest();
    for (std::size_t k = begin; k < end; ++k) {
      const float x = key(order_[k], d);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    if (hi - lo > widest) {
      widest = hi - lo;
      axis = d;
    }
  }
  const int left = count / 2;
  const std::size_t mid = begin + (end - begin) * static_cast<std::size_t>(left) / static_cast<std::size_t>(count);
  const auto first = order_.begin() + static_cast<std::ptrdiff_t>(begin);
  std::nth_element(first, order_.begin() + static_cast<std::ptrdiff_t>(mid),
                   order_.begin() + static_cast<std::ptrdiff_t>(end),
                   [&](std::size_t a, std::size_t b) { return key(a, axis) < key(b, axis); });
  split(begin, mid, left, dims, key);
  split(mid, end, count - left, dims, key);
}

void MedianSplitInitialiser::initialise(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                                        int count, double covariance_floor_m2,
                                        std::vector<GaussianComponent>& components) {
  components.clear();
  const std::size_t n = points_W.size();
  if (n == 0 || count < 1) return;
  assert(static_cast<std::size_t>(count) <= n);
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  ranges_.clear();
  if (pixels.size() == n) {
    split(0, n, count, 2, [&](std::size_t i, int d) {
      return static_cast<float>(d == 0 ? pixels[i].u : pixels[i].v);
    });
  } else {
    split(0, n, count, 3, [&](std::size_t i, int d) { return points_W[i][d]; });
  }

  components.reserve(ranges_.size());
  for (const auto& [begin, end] : ranges_) {
    // Two passes in double (mean, then centred scatter): exact enough far from the origin.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = begin; k < end; ++k) mean += points_W[order_[k]].cast<double>();
    const double size = static_cast<double>(end - begin);
    mean /= size;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (std::size_t k = begin; k < end; ++k) {
      const Eigen::Vector3d d = points_W[order_[k]].cast<double>() - mean;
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

#include "robot_agent/mapping/em/median_split_initialiser.h"

#include <algorithm>
#include <cassert>
#include <limits>

#include "robot_agent/mapping/em/gaussian_math.h"

namespace murmur::mapping {

void MedianSplitInitialiser::split(std::size_t begin, std::size_t end, int count, int dims) {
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
      lo = std::min(lo, items_[k].key[d]);
      hi = std::max(hi, items_[k].key[d]);
    }
    if (hi - lo > widest) {
      widest = hi - lo;
      axis = d;
    }
  }
  const int left = count / 2;
  const std::size_t mid = begin + (end - begin) * static_cast<std::size_t>(left) / static_cast<std::size_t>(count);
  const auto at = [&](std::size_t k) { return items_.begin() + static_cast<std::ptrdiff_t>(k); };
  std::nth_element(at(begin), at(mid), at(end), [axis](const Item& a, const Item& b) { return a.key[axis] < b.key[axis]; });
  split(begin, mid, left, dims);
  split(mid, end, count - left, dims);
}

void MedianSplitInitialiser::initialise(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                                        int count, double covariance_floor_m2,
                                        std::vector<GaussianComponent>& components) {
  components.clear();
  const std::size_t n = points_W.size();
  if (n == 0 || count < 1) return;
  assert(static_cast<std::size_t>(count) <= n);
  items_.resize(n);
  const bool use_pixels = pixels.size() == n;
  for (std::size_t i = 0; i < n; ++i) {
    Item& it = items_[i];
    it.p = points_W[i];
    if (use_pixels) {
      it.key[0] = static_cast<float>(pixels[i].u);
      it.key[1] = static_cast<float>(pixels[i].v);
      it.key[2] = 0.0F;
    } else {
      for (int d = 0; d < 3; ++d) it.key[d] = points_W[i][d];
    }
  }
  ranges_.clear();
  split(0, n, count, use_pixels ? 2 : 3);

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

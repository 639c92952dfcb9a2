#include "robot_agent/mapping/em/median_split_initialiser.h"

#include <algorithm>
#include <cassert>
#include <limits>

#include <Eigen/Eigenvalues>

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

std::pair<Eigen::Vector3d, Eigen::Matrix3d> MedianSplitInitialiser::moments(std::size_t begin, std::size_t end) const {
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
  return {mean, scatter / size};
}

std::size_t MedianSplitInitialiser::bestCut(std::size_t begin, std::size_t end, const Eigen::Vector3d& axis,
                                            const Eigen::Vector3d& centre, std::size_t min_half) {
  // Sorted along the axis, the cut that leaves the least squared spread along it on both sides
  // (1D two-means): at the gap between two depths when there is one. Each point is projected
  // once; the sort carries its item along.
  const std::size_t n = end - begin;
  keyed_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Item& it = items_[begin + k];
    keyed_[k] = {(it.p.cast<double>() - centre).dot(axis), it};
  }
  std::sort(keyed_.begin(), keyed_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  prefix_.assign(n + 1, {0.0, 0.0});
  for (std::size_t k = 0; k < n; ++k) {
    items_[begin + k] = keyed_[k].second;
    const double x = keyed_[k].first;
    prefix_[k + 1] = {prefix_[k].first + x, prefix_[k].second + x * x};
  }
  const auto spread = [&](std::size_t a, std::size_t b) {  // squared deviations of [a, b)
    const double s = prefix_[b].first - prefix_[a].first, q = prefix_[b].second - prefix_[a].second;
    return q - s * s / static_cast<double>(b - a);
  };
  std::size_t best = n / 2;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t k = min_half; k + min_half <= n; ++k)
    if (const double cost = spread(0, k) + spread(k, n); cost < best_cost) {
      best_cost = cost;
      best = k;
    }
  return best;
}

void MedianSplitInitialiser::thin(const ThicknessBound& bound) {
  if (bound.max_thickness_m <= 0.0) return;
  const double max_variance = bound.max_thickness_m * bound.max_thickness_m;
  const std::size_t min_half = std::max<std::size_t>(1, bound.min_half_points);
  pending_.assign(ranges_.rbegin(), ranges_.rend());  // a stack, first on top
  ranges_.clear();
  while (!pending_.empty()) {
    const auto [begin, end] = pending_.back();
    pending_.pop_back();
    if (end - begin < 2 * min_half) {
      ranges_.emplace_back(begin, end);
      continue;
    }
    const auto [mean, covariance] = moments(begin, end);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);  // eigenvalues ascending
    if (eig.eigenvalues()[0] <= max_variance) {
      ranges_.emplace_back(begin, end);
      continue;
    }
    const std::size_t mid = begin + bestCut(begin, end, eig.eigenvectors().col(0), mean, min_half);
    pending_.emplace_back(mid, end);
    pending_.emplace_back(begin, mid);  // on top: halves come out in order
  }
}

void MedianSplitInitialiser::initialise(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                                        int count, double covariance_floor_m2,
                                        std::vector<GaussianComponent>& components, const ThicknessBound& bound) {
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
  thin(bound);

  components.reserve(ranges_.size());
  for (const auto& [begin, end] : ranges_) {
    const auto [mean, covariance] = moments(begin, end);
    const FlooredGaussian g = floorCovariance(covariance, covariance_floor_m2);
    GaussianComponent c;
    c.origin_W = Eigen::Vector3f::Zero();  // set by the fitter
    c.support = static_cast<float>(end - begin);
    c.mean_W = mean.cast<float>();
    c.covariance = g.covariance.cast<float>();
    components.push_back(c);
  }
}

}  // namespace murmur::mapping

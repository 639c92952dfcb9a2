#include "robot_agent/mapping/em/gmm_fitter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "robot_agent/mapping/em/gaussian_math.h"

namespace murmur::mapping {
namespace {

// A component whose responsibilities sum to less than this has no points left: it is removed
// from the mixture (its M-step would divide by ~0). Textbook EM keeps it with weight ~0, which
// changes the likelihood by less than this many points' worth of density.
constexpr double kDeadSupport = 1e-6;
// Grid cell edge as a multiple of the median component's k-sigma half-extent (docs/mapping_em.md).
constexpr float kCellPerHalfExtent = 0.5F;
// Coordinates beyond this are treated like NaN: squared offsets of such points would overflow
// float covariances, and no map is 1000 km across.
constexpr float kMaxAbsCoordinateM = 1e6F;

}  // namespace

std::size_t GmmFitter::gather(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                              const std::uint8_t* flags, std::uint8_t wanted) {
  points_.clear();
  pixels_.clear();
  const bool use_pixels =
      config_.initialisation == EmInitialisation::kPixelTiles && pixels.size() == points_W.size();
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < points_W.size(); ++i) {
    if (flags != nullptr && flags[i] != wanted) continue;
    if (!(points_W[i].cwiseAbs().maxCoeff() <= kMaxAbsCoordinateM)) {  // also catches NaN
      ++skipped;
      continue;
    }
    points_.push_back(points_W[i]);
    if (use_pixels) pixels_.push_back(pixels[i]);
  }
  return skipped;
}

void GmmFitter::initialiseGathered(bool in_range, std::vector<GaussianComponent>& initial) {
  initial.clear();
  const std::size_t n = points_.size();
  if (n == 0) return;
  const std::size_t per = static_cast<std::size_t>(std::max(1, config_.points_per_component));
  const int count = static_cast<int>(std::max<std::size_t>(1, n / per));
  // Only surfaces have a thickness: no-return ends model free space, not a structure.
  MedianSplitInitialiser::ThicknessBound bound;
  bound.max_thickness_m = in_range ? config_.max_thickness_m : 0.0;
  bound.min_half_points = static_cast<std::size_t>(std::max(1, config_.thickness_min_half_points));
  initialiser_.initialise(points_, pixels_, count, config_.covariance_floor_m2, initial, bound);
}

std::vector<GaussianComponent> GmmFitter::initialMixture(std::span<const Eigen::Vector3f> points_W,
                                                         std::span<const PixelIndex> pixels, bool in_range) {
  gather(points_W, pixels, nullptr, 0);
  std::vector<GaussianComponent> initial;
  initialiseGathered(in_range, initial);
  return initial;
}

GmmFitter::FrameStats GmmFitter::fit(const PointCloud& cloud, std::vector<GaussianComponent>& components) {
  FrameStats stats;
  const std::uint8_t* flags = cloud.in_range.size() == cloud.size() ? cloud.in_range.data() : nullptr;
  std::size_t skipped = gather(cloud.points_W, cloud.pixels, flags, 1);
  stats.in_range = fitGathered(cloud.origin_W, true, components);
  stats.in_range.skipped_non_finite = skipped;
  if (flags == nullptr) return stats;  // no flags: every point counts as a return
  skipped = gather(cloud.points_W, cloud.pixels, flags, 0);
  stats.out_of_range = fitGathered(cloud.origin_W, false, components);
  stats.out_of_range.skipped_non_finite = skipped;
  return stats;
}

GmmFitter::Stats GmmFitter::fitPoints(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                                      const Eigen::Vector3f& origin_W, bool in_range,
                                      std::vector<GaussianComponent>& components) {
  const std::size_t skipped = gather(points_W, pixels, nullptr, 0);
  Stats stats = fitGathered(origin_W, in_range, components);
  stats.skipped_non_finite = skipped;
  return stats;
}

void GmmFitter::setModel(std::size_t j, const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance,
                         double weight) {
  const FlooredGaussian g = floorCovariance(covariance, config_.covariance_floor_m2);
  work_[j].mean_W = mean.cast<float>();
  work_[j].covariance = g.covariance.cast<float>();
  Model& m = models_[j];
  m.mean = work_[j].mean_W;
  m.p00 = static_cast<float>(g.precision(0, 0));
  m.p01 = static_cast<float>(g.precision(0, 1));
  m.p02 = static_cast<float>(g.precision(0, 2));
  m.p11 = static_cast<float>(g.precision(1, 1));
  m.p12 = static_cast<float>(g.precision(1, 2));
  m.p22 = static_cast<float>(g.precision(2, 2));
  m.log_norm = static_cast<float>(std::log(weight) - 0.5 * g.log_det - kLog2Pi3Half);
  const double k = config_.neighbourhood_sigma;
  AxisBox& b = boxes_[j];
  const Eigen::Vector3f h = (k * g.covariance.diagonal().cwiseSqrt()).cast<float>();
  b.centre_W = work_[j].mean_W;
  b.lo_W = b.centre_W - h;
  b.hi_W = b.centre_W + h;
  b.axes_W = g.axes.cast<float>();
  b.half_m = (k * g.eigenvalues.cwiseSqrt()).cast<float>();
}

GmmFitter::Stats GmmFitter::fitGathered(const Eigen::Vector3f& origin_W, bool in_range,
                                        std::vector<GaussianComponent>& components) {
  Stats stats;
  const std::size_t n = points_.size();
  stats.points = n;
  if (n == 0) return stats;
  initialiseGathered(in_range, work_);
  const std::size_t count = work_.size();
  stats.initial_components = static_cast<int>(count);
  models_.resize(count);
  alive_.assign(count, 1);
  boxes_.resize(count);
  acc_.resize(count);
  const Eigen::Index padded = (static_cast<Eigen::Index>(count) + 7) & ~Eigen::Index{7};
  soa_.resize(padded, 10);
  cell_acc_.resize(padded, 10);
  lp_.resize(4 * (padded + 8));  // the kernel scratch: four points at a time
  const double inv_n = 1.0 / static_cast<double>(n);
  std::vector<float>& half = scratch_;  // k-sigma half-extents, for the cell size
  half.resize(count);
  const float k = static_cast<float>(config_.neighbourhood_sigma);
  for (std::size_t j = 0; j < count; ++j) {
    setModel(j, work_[j].mean_W.cast<double>(), work_[j].covariance.cast<double>(), work_[j].support * inv_n);
    half[j] = k * std::sqrt(work_[j].covariance.diagonal().maxCoeff());
  }
  std::nth_element(half.begin(), half.begin() + static_cast<std::ptrdiff_t>(count / 2), half.end());
  grid_.build(points_, kCellPerHalfExtent * half[count / 2], 8 * n + 4096);

  sorted_.resize(n);
  const std::span<const std::uint32_t> order = grid_.order();
  for (std::size_t pos = 0; pos < n; ++pos) sorted_[pos] = points_[order[pos]];

  double previous = -std::numeric_limits<double>::infinity();
  double candidates_sum = 0.0;
  for (int it = 0; it < config_.max_iterations; ++it) {
    for (std::size_t j = 0; j < count; ++j) boxes_[j].valid = alive_[j] != 0;
    grid_.assign(boxes_);
    double evaluated = 0.0;
    const double ll = expectation(evaluated);
    candidates_sum += evaluated;
    stats.iterations = it + 1;
    stats.mean_log_likelihood = ll;
    stats.converged = it > 0 && ll - previous < config_.log_likelihood_tolerance;
    maximisation();
    if (stats.converged) break;
    previous = ll;
  }
  if (stats.iterations > 0) stats.mean_candidates = candidates_sum / stats.iterations;

  for (std::size_t j = 0; j < count; ++j) {
    if (!alive_[j] || !(work_[j].support >= config_.min_support_points)) continue;
    GaussianComponent c = work_[j];
    c.id = ComponentId{};
    c.origin_W = origin_W;
    c.in_range = in_range;
    components.push_back(c);
    ++stats.components;
  }
  return stats;
}

void GmmFitter::maximisation() {
  const double inv_n = 1.0 / static_cast<double>(points_.size());
  for (std::size_t j = 0; j < models_.size(); ++j) {
    if (!alive_[j]) continue;
    const Accumulator& a = acc_[j];
    if (a.r < kDeadSupport) {
      alive_[j] = 0;
      work_[j].support = 0.0F;
      continue;
    }
    const Eigen::Vector3d shift = a.s1 / a.r;
    Eigen::Matrix3d cov;
    cov << a.s2[0], a.s2[1], a.s2[2], a.s2[1], a.s2[3], a.s2[4], a.s2[2], a.s2[4], a.s2[5];
    cov = cov / a.r - shift * shift.transpose();
    work_[j].support = static_cast<float>(a.r);
    setModel(j, work_[j].mean_W.cast<double>() + shift, cov, a.r * inv_n);
  }
}

}  // namespace murmur::mapping

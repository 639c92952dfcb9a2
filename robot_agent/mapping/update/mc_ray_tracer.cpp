#include "robot_agent/mapping/update/mc_ray_tracer.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "common/geometry/splitmix64.h"

namespace murmur::mapping {
namespace {

// Standard-normal quantiles at u = i / kSize, for inverse-CDF sampling with linear
// interpolation: portable and bit-reproducible (std::normal_distribution is not specified
// across standard libraries) and ~10x cheaper than Box-Muller. Interpolation only coarsens the
// two end intervals (|z| > 3.37), which the 3-sigma truncation rejects anyway.
class NormalQuantiles {
 public:
  static constexpr int kBits = 12;
  static constexpr int kSize = 1 << kBits;

  NormalQuantiles() {
    for (int i = 0; i <= kSize; ++i) {
      const double u = std::clamp(static_cast<double>(i) / kSize, 1e-9, 1.0 - 1e-9);
      double lo = -8.0;
      double hi = 8.0;
      for (int it = 0; it < 50; ++it) {  // bisection on Phi(x) = erfc(-x / sqrt 2) / 2
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::numbers::sqrt2) < u ? lo : hi) = mid;
      }
      q_[static_cast<std::size_t>(i)] = static_cast<float>(0.5 * (lo + hi));
    }
  }
  /// A standard normal from 32 uniform bits.
  float operator()(std::uint32_t bits) const {
    const std::uint32_t i = bits >> (32 - kBits);
    const float frac = static_cast<float>(bits & ((1U << (32 - kBits)) - 1U)) * (1.0F / (1U << (32 - kBits)));
    const float a = q_[i];
    return a + frac * (q_[i + 1] - a);
  }

 private:
  std::array<float, kSize + 1> q_{};
};

// Marks the samples within core_sigma of the component's surface, along its thinnest axis
// (the normal of a flat component): only those protect their cells from the batch's misses.
// A sample in the Gaussian's tail in front of a surface lies in free space.
void appendSurfaceCore(const GaussianComponent& c, std::span<const Eigen::Vector3f> samples, float core_sigma,
                       std::vector<std::uint8_t>& protects) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(c.covariance);
  const Eigen::Vector3f normal = eig.eigenvectors().col(0);
  const float limit = core_sigma * std::sqrt(std::max(eig.eigenvalues()(0), 0.0F));
  for (const Eigen::Vector3f& p : samples) protects.push_back(std::abs(normal.dot(p - c.mean_W)) <= limit ? 1 : 0);
}

const NormalQuantiles& normalQuantiles() {
  static const NormalQuantiles table;
  return table;
}

class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed) : state_(seed), table_(normalQuantiles()) {}
  float next() {
    if (has_spare_) {
      has_spare_ = false;
      return table_(static_cast<std::uint32_t>(spare_bits_));
    }
    const std::uint64_t bits = geometry::splitmix64(state_);
    spare_bits_ = bits;
    has_spare_ = true;
    return table_(static_cast<std::uint32_t>(bits >> 32));
  }

 private:
  std::uint64_t state_;
  const NormalQuantiles& table_;
  std::uint64_t spare_bits_ = 0;
  bool has_spare_ = false;
};

// Beam by beam, in order (the paper's tracing): the number of beams that met the grid, or
// `cells` when given (only cells inside it are updated).
std::uint64_t integrateOneByOne(OccupancyGrid& grid, const Eigen::Vector3f& origin_W,
                                std::span<const Eigen::Vector3f> ends_W, bool in_range, const geometry::CellBox* cells) {
  std::uint64_t hitting = 0;
  for (const Eigen::Vector3f& end_W : ends_W) {
    const bool met = cells ? grid.integrateBeam(origin_W, end_W, in_range, *cells)
                           : grid.integrateBeam(origin_W, end_W, in_range);
    hitting += met ? 1 : 0;
  }
  return hitting;
}

}  // namespace

void McRayTracer::Config::validate(config::Issues& issues) const {
  issues.check(samples_per_support > 0.0F && std::isfinite(samples_per_support), "samples_per_support", "must be > 0");
  issues.check(max_samples_per_component >= 1, "max_samples_per_component", "must be >= 1");
  issues.check(truncate_sigma >= 1.0F && std::isfinite(truncate_sigma), "truncate_sigma", "must be >= 1");
  issues.check(surface_core_sigma >= 0.0F && std::isfinite(surface_core_sigma), "surface_core_sigma",
               "must be >= 0 (0: every beam alone)");
  issues.check(in_plane_truncate_sigma == 0.0F || (in_plane_truncate_sigma >= 1.0F && std::isfinite(in_plane_truncate_sigma)),
               "in_plane_truncate_sigma", "must be 0 (off) or >= 1");
}

McRayTracer::McRayTracer() : McRayTracer(Config{}) {}

McRayTracer::McRayTracer(const Config& config) : config_(config) {
  [[maybe_unused]] config::Issues issues;
  config.validate(issues);
  assert(issues.empty() && "invalid McRayTracer::Config");
}

int McRayTracer::sampleCount(float support) const {
  if (!(support > 0.0F)) return 0;
  const double n = std::ceil(static_cast<double>(support) * config_.samples_per_support);
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(config_.max_samples_per_component)));
}

void McRayTracer::sample(const GaussianComponent& c, std::uint64_t seed, std::vector<Eigen::Vector3f>& out) const {
  const int n = sampleCount(c.support);
  if (n == 0) return;
  std::uint64_t mix = seed ^ (c.id.value * 0xD1B54A32D192ED03ULL);
  NormalStream normals(geometry::splitmix64(mix));
  const float max_sq = config_.truncate_sigma * config_.truncate_sigma;
  if (config_.in_plane_truncate_sigma > 0.0F && c.in_range) {
    // In the eigenbasis (ascending eigenvalues: axis 0 is the normal): the ball, and the box
    // on the two in-plane axes.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(c.covariance);
    if (eig.info() != Eigen::Success) return;
    const Eigen::Matrix3f A = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0F).cwiseSqrt().asDiagonal();
    const float box = config_.in_plane_truncate_sigma;
    const auto outside = [&](const Eigen::Vector3f& z) {
      return z.squaredNorm() > max_sq || std::abs(z(1)) > box || std::abs(z(2)) > box;
    };
    for (int k = 0; k < n; ++k) {
      Eigen::Vector3f z(normals.next(), normals.next(), normals.next());
      while (outside(z)) z = Eigen::Vector3f(normals.next(), normals.next(), normals.next());
      out.push_back(c.mean_W + A * z);
    }
    return;
  }
  const Eigen::LLT<Eigen::Matrix3f> llt(c.covariance);
  if (llt.info() != Eigen::Success) return;  // store-validated components never take this path
  const Eigen::Matrix3f L = llt.matrixL();
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3f z(normals.next(), normals.next(), normals.next());
    while (z.squaredNorm() > max_sq) z = Eigen::Vector3f(normals.next(), normals.next(), normals.next());
    out.push_back(c.mean_W + L * z);
  }
}

void McRayTracer::stopAtCore(const GaussianComponent& c, std::span<Eigen::Vector3f> ends) const {
  // The core is the slab |n . (x - mean)| <= core_sigma sigma_n about the thinnest axis n; a
  // beam from the origin enters it at the face on the origin's side. An end beyond that face
  // (in the core, or behind it) moves back along its beam onto the face.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(c.covariance);
  const Eigen::Vector3f normal = eig.eigenvectors().col(0);
  const float half = config_.surface_core_sigma * std::sqrt(std::max(eig.eigenvalues()(0), 0.0F));
  const float d_origin = normal.dot(c.origin_W - c.mean_W);
  if (std::abs(d_origin) <= half) return;  // the sensor stood inside the slab: no front face
  const float face = d_origin > 0.0F ? half : -half;
  for (Eigen::Vector3f& end : ends) {
    const float d_end = normal.dot(end - c.mean_W);
    if ((d_origin > 0.0F && d_end >= face) || (d_origin < 0.0F && d_end <= face)) continue;  // in front of the face
    if (std::abs(d_origin - d_end) < 1e-9F) continue;
    const float t = (d_origin - face) / (d_origin - d_end);  // in (0, 1]: the face lies between origin and end
    end = c.origin_W + t * (end - c.origin_W);
  }
}

void McRayTracer::traceFrames(std::span<const GaussianComponent* const> components, std::uint64_t seed,
                              const geometry::CellBox& cells, OccupancyGrid& grid, Stats& stats) const {
  // Out-of-range components model no-return beams: free space only (Sec. IV-A). Only the
  // part of each beam inside `cells` is walked (Fig. 3).
  std::vector<Eigen::Vector3f> samples;
  if (config_.surface_core_sigma <= 0.0F) {  // every beam alone, in order (the paper's)
    for (const GaussianComponent* c : components) {
      samples.clear();
      sample(*c, seed, samples);
      ++stats.components;
      stats.beams += samples.size();
      stats.beams_hitting += integrateOneByOne(grid, c->origin_W, samples, c->in_range, &cells);
    }
    return;
  }
  std::vector<std::uint8_t> in_range;
  std::vector<std::uint8_t> protects;
  for (std::size_t i = 0; i < components.size();) {
    // One run of components with the same origin (one frame's, as ids follow frames) is one
    // batch of beams, hits first.
    const Eigen::Vector3f origin_W = components[i]->origin_W;
    samples.clear();
    in_range.clear();
    protects.clear();
    for (; i < components.size() && components[i]->origin_W == origin_W; ++i) {
      const std::size_t first = samples.size();
      sample(*components[i], seed, samples);
      if (config_.stop_at_surface_core && components[i]->in_range) stopAtCore(*components[i], std::span(samples).subspan(first));
      in_range.resize(samples.size(), components[i]->in_range ? 1 : 0);
      appendSurfaceCore(*components[i], std::span(samples).subspan(first), config_.surface_core_sigma, protects);
      ++stats.components;
    }
    stats.beams += samples.size();
    stats.beams_hitting += grid.integrate(BeamBatch{origin_W, samples, in_range, protects}, cells);
  }
}

McRayTracer::Stats McRayTracer::traceCells(const GmmStore& store, const geometry::CellBox& cells, std::uint64_t seed,
                                           OccupancyGrid& grid) const {
  Stats stats;
  const geometry::CellBox target = cells.intersect(grid.box());
  if (target.empty()) return stats;
  assert(config_.truncate_sigma <= store.config().sigma_extent * 1.0001F);
  std::vector<const GmmStore::Entry*> entries;
  store.queryBeamBox(Aabb::ofCells(target, grid.config().resolution_m), entries);
  std::vector<const GaussianComponent*> components;
  components.reserve(entries.size());
  for (const GmmStore::Entry* e : entries) components.push_back(&e->component);
  traceFrames(components, seed, target, grid, stats);
  return stats;
}

McRayTracer::Stats McRayTracer::traceExposed(const GmmStore& store, const ExposedSlabs& slabs, std::uint64_t seed,
                                             OccupancyGrid& grid) const {
  Stats stats;
  for (int i = 0; i < slabs.count; ++i) {
    const Stats s = traceCells(store, slabs.boxes[static_cast<std::size_t>(i)], seed, grid);
    stats.components += s.components;
    stats.beams += s.beams;
    stats.beams_hitting += s.beams_hitting;
  }
  return stats;
}

McRayTracer::Stats McRayTracer::traceComponents(std::span<const GaussianComponent> components, std::uint64_t seed,
                                                OccupancyGrid& grid) const {
  Stats stats;
  std::vector<const GaussianComponent*> pointers;
  pointers.reserve(components.size());
  for (const GaussianComponent& c : components) pointers.push_back(&c);
  traceFrames(pointers, seed, grid.box(), grid, stats);
  return stats;
}

McRayTracer::Stats McRayTracer::traceSupportRaise(const GaussianComponent& c, float from_support, std::uint64_t seed,
                                                  OccupancyGrid& grid) const {
  Stats stats;
  const auto first = static_cast<std::size_t>(sampleCount(from_support));
  if (static_cast<std::size_t>(sampleCount(c.support)) <= first) return stats;
  std::vector<Eigen::Vector3f> samples;
  sample(c, seed, samples);  // the whole stream: rejection sampling makes the k-th sample depend on all before it
  ++stats.components;
  stats.beams += samples.size() - first;
  if (config_.surface_core_sigma <= 0.0F) {
    stats.beams_hitting += integrateOneByOne(grid, c.origin_W, std::span(samples).subspan(first), c.in_range, nullptr);
    return stats;
  }
  if (config_.stop_at_surface_core && c.in_range) stopAtCore(c, samples);
  const std::vector<std::uint8_t> in_range(samples.size(), c.in_range ? 1 : 0);
  std::vector<std::uint8_t> protects;
  appendSurfaceCore(c, samples, config_.surface_core_sigma, protects);
  stats.beams_hitting += grid.integrate(BeamBatch{c.origin_W, samples, in_range, protects}, grid.box(), first);
  return stats;
}

}  // namespace murmur::mapping

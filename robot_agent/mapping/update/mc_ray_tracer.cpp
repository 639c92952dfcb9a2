#include "robot_agent/mapping/update/mc_ray_tracer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

namespace murmur::mapping {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Standard normals by Box-Muller from a splitmix64 stream: portable and bit-reproducible
// (std::normal_distribution is not specified across standard libraries).
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed) : state_(seed) {}
  float next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(splitmix64(state_) >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(splitmix64(state_) >> 11) * 0x1.0p-53;         // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = static_cast<float>(r * std::sin(a));
    has_spare_ = true;
    return static_cast<float>(r * std::cos(a));
  }

 private:
  std::uint64_t state_;
  float spare_ = 0.0F;
  bool has_spare_ = false;
};

Aabb worldBox(const CellBox& cells, float resolution_m) {
  return Aabb{cells.min.cast<float>() * resolution_m, cells.max.cast<float>() * resolution_m};
}

// Slab test of the segment a -> b against a closed box (a cheap reject before traversal).
bool segmentMeets(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Aabb& box) {
  float t0 = 0.0F;
  float t1 = 1.0F;
  for (int i = 0; i < 3; ++i) {
    const float d = b[i] - a[i];
    if (d == 0.0F) {
      if (a[i] < box.min_W[i] || a[i] > box.max_W[i]) return false;
      continue;
    }
    float ta = (box.min_W[i] - a[i]) / d;
    float tb = (box.max_W[i] - a[i]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

void McRayTracer::Config::validate(config::Issues& issues) const {
  issues.check(samples_per_support > 0.0F && std::isfinite(samples_per_support), "samples_per_support", "must be > 0");
  issues.check(max_samples_per_component >= 1, "max_samples_per_component", "must be >= 1");
  issues.check(truncate_sigma >= 1.0F && std::isfinite(truncate_sigma), "truncate_sigma", "must be >= 1");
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
  const Eigen::LLT<Eigen::Matrix3f> llt(c.covariance);
  if (llt.info() != Eigen::Success) return;  // store-validated components never take this path
  const Eigen::Matrix3f L = llt.matrixL();
  std::uint64_t mix = seed ^ (c.id.value * 0xD1B54A32D192ED03ULL);
  NormalStream normals(splitmix64(mix));
  const float max_sq = config_.truncate_sigma * config_.truncate_sigma;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3f z(normals.next(), normals.next(), normals.next());
    while (z.squaredNorm() > max_sq) z = Eigen::Vector3f(normals.next(), normals.next(), normals.next());
    out.push_back(c.mean_W + L * z);
  }
}

void McRayTracer::traceOne(const GaussianComponent& c, std::uint64_t seed, const CellBox& cells, OccupancyGrid& grid,
                           std::vector<Eigen::Vector3f>& scratch, Stats& stats) const {
  scratch.clear();
  sample(c, seed, scratch);
  const CellBox target = cells.intersect(grid.box());
  // Inflated a little: the pre-test only saves work and must never reject a beam whose
  // traversal (different rounding) would touch a target cell.
  constexpr float kRejectMarginM = 1e-3F;
  const Aabb target_W = worldBox(target, grid.config().resolution_m).inflated(kRejectMarginM);
  const bool whole_box = target.min == grid.box().min && target.max == grid.box().max;
  ++stats.components;
  for (const Eigen::Vector3f& end_W : scratch) {
    ++stats.beams;
    if (!segmentMeets(c.origin_W, end_W, target_W)) continue;
    ++stats.beams_hitting;
    // Out-of-range components model no-return beams: free space only (Sec. IV-A).
    if (whole_box) {
      grid.integrateBeam(c.origin_W, end_W, c.in_range);
    } else {
      grid.integrateBeam(c.origin_W, end_W, c.in_range, target);
    }
  }
}

McRayTracer::Stats McRayTracer::traceCells(const GmmStore& store, const CellBox& cells, std::uint64_t seed,
                                           OccupancyGrid& grid) const {
  Stats stats;
  const CellBox target = cells.intersect(grid.box());
  if (target.empty()) return stats;
  assert(config_.truncate_sigma <= store.config().sigma_extent * 1.0001F);
  std::vector<const GmmStore::Entry*> entries;
  store.queryBeamBox(worldBox(target, grid.config().resolution_m), entries);
  std::vector<Eigen::Vector3f> scratch;
  for (const GmmStore::Entry* e : entries) traceOne(e->component, seed, target, grid, scratch, stats);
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
  std::vector<Eigen::Vector3f> scratch;
  for (const GaussianComponent& c : components) traceOne(c, seed, grid.box(), grid, scratch, stats);
  return stats;
}

}  // namespace murmur::mapping

#include "world_sim/motion/start_pose_sampler.h"

#include "common/geometry/splitmix64.h"

namespace murmur::motion {

void StartPoseSampler::Config::validate(murmur::config::Issues& issues) const {
  issues.check(height_above_floor_m > 0.0, "height_above_floor_m", "must be > 0");
  issues.check(clearance_margin_m >= 0.0, "clearance_margin_m", "must be >= 0");
  issues.check(min_separation_m >= 0.0, "min_separation_m", "must be >= 0");
  issues.check(border_m >= 0.0, "border_m", "must be >= 0");
  issues.check(max_attempts > 0, "max_attempts", "must be > 0");
  const bool off = (region_min_m.array() > region_max_m.array()).all();
  issues.check(hasRegion() || off, "region_max_m", "must be >= region_min_m on every axis (or min > max on all: no region)");
  if (hasRegion())
    issues.check((region_max_m - region_min_m).head<2>().minCoeff() > 2.0 * border_m, "region_max_m",
                 "the region must be wider than twice border_m along x and y");
}

std::vector<Eigen::Vector3d> StartPoseSampler::sample(const CollisionChecker& checker,
                                                      const Eigen::AlignedBox3d& bounds_W, int count,
                                                      std::uint64_t seed, const Config& config) {
  std::vector<Eigen::Vector3d> out;
  geometry::SplitMix64 rng(seed);
  const double need = checker.config().radius_m + config.clearance_margin_m;
  const Eigen::Vector2d lo = bounds_W.min().head<2>().array() + config.border_m;
  const Eigen::Vector2d hi = bounds_W.max().head<2>().array() - config.border_m;
  for (int attempt = 0; attempt < config.max_attempts && static_cast<int>(out.size()) < count; ++attempt) {
    const double ux = rng.unit();
    const double uy = rng.unit();
    const Eigen::Vector3d p(lo.x() + ux * (hi.x() - lo.x()), lo.y() + uy * (hi.y() - lo.y()),
                            config.floor_z_m + config.height_above_floor_m);
    if (checker.clearance(p, need) <= need) continue;
    bool separated = true;
    for (const Eigen::Vector3d& q : out) separated = separated && (q - p).norm() >= config.min_separation_m;
    if (separated) out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3d> StartPoseSampler::sampleInWorld(const CollisionChecker& checker, const scene::World& world,
                                                             int count, std::uint64_t seed, Config config) {
  const Eigen::AlignedBox3d box = config.hasRegion() ? Eigen::AlignedBox3d(config.region_min_m, config.region_max_m)
                                                    : world.start_region_W.value_or(world.bounds_W);
  if (config.floor_z_m == 0.0) config.floor_z_m = box.min().z();
  return sample(checker, box, count, seed, config);
}

}  // namespace murmur::motion

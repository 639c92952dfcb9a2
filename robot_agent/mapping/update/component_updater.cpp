#include "robot_agent/mapping/update/component_updater.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <unordered_map>

namespace murmur::mapping {
namespace {

// Below this squared distance a point sits on the mean: cap its weight instead of dividing by 0.
constexpr float kMinMahalanobisSq = 1e-6F;

}  // namespace

void ComponentUpdater::Config::validate(config::Issues& issues) const {
  issues.check(d_ll > 0.0F && std::isfinite(d_ll), "d_ll", "must be > 0");
  issues.check(d_s_m >= 0.0F && std::isfinite(d_s_m), "d_s_m", "must be >= 0");
}

ComponentUpdater::ComponentUpdater() : ComponentUpdater(Config{}) {}

ComponentUpdater::ComponentUpdater(const Config& config) : config_(config) {
  [[maybe_unused]] config::Issues issues;
  config.validate(issues);
  assert(issues.empty() && "invalid ComponentUpdater::Config");
}

ComponentUpdater::Result ComponentUpdater::match(const BeamBatch& beams, std::span<const std::uint32_t> novel,
                                                 std::span<const std::uint8_t> free_space, const GmmStore& store) const {
  assert(novel.size() == free_space.size());
  assert(config_.d_ll <= store.config().sigma_extent * store.config().sigma_extent * 1.0001F);
  Result result;
  std::unordered_map<ComponentId, float> added;
  std::vector<const GmmStore::Entry*> candidates;
  std::vector<std::pair<const GmmStore::Entry*, float>> matches;
  const float d_s_sq = config_.d_s_m * config_.d_s_m;
  for (std::size_t n = 0; n < novel.size(); ++n) {
    const std::uint32_t i = novel[n];
    const Eigen::Vector3f& z = beams.ends_W[i];
    if (!z.allFinite()) continue;  // neither matched nor handed to EM
    const bool in_range = beams.in_range[i] != 0;
    // Out-of-range beams carry free space only; in-range ones when their free part is novel.
    const bool needs_origin = !in_range || free_space[n] != 0;
    store.queryBox(Aabb{z, z}, candidates);
    matches.clear();
    float inv_sum = 0.0F;
    for (const GmmStore::Entry* e : candidates) {
      const GaussianComponent& c = e->component;
      if (c.in_range != in_range) continue;
      if (needs_origin && (c.origin_W - beams.origin_W).squaredNorm() >= d_s_sq) continue;
      const Eigen::Vector3f r = z - c.mean_W;
      const float d = r.dot(e->information * r);
      if (!(d < config_.d_ll)) continue;
      const float inv = 1.0F / std::max(d, kMinMahalanobisSq);
      matches.emplace_back(e, inv);
      inv_sum += inv;
    }
    if (matches.empty()) {
      result.unmatched.push_back(i);
      continue;
    }
    ++result.matched_points;
    for (const auto& [e, inv] : matches) added[e->component.id] += inv / inv_sum;
  }
  result.raised.reserve(added.size());
  for (const auto& [id, delta] : added) result.raised.push_back({id, delta});
  std::sort(result.raised.begin(), result.raised.end(),
            [](const SupportIncrement& a, const SupportIncrement& b) { return a.id < b.id; });
  return result;
}

}  // namespace murmur::mapping

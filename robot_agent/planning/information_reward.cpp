#include "robot_agent/planning/information_reward.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "robot_agent/planning/ray_traversal.h"

namespace murmur::planning {

void InformationReward::Config::validate(config::Issues& issues) const {
  issues.nested("camera", camera);
  issues.nested("csqmi", csqmi);
  issues.check(min_reach_probability >= 0.0 && min_reach_probability < 1.0, "min_reach_probability", "must be in [0, 1)");
  issues.check(known_free_below >= 0.0 && known_free_below < 0.5, "known_free_below", "must be in [0, 0.5)");
  issues.check(known_occupied_above > 0.5 && known_occupied_above <= 1.0, "known_occupied_above", "must be in (0.5, 1]");
  issues.check(observed_free_below < 1.0, "observed_free_below", "must be < 1 (<= 0: off)");
}

InformationReward::InformationReward(Config config)
    : config_(config), camera_(config.camera), csqmi_(config.csqmi) {}

double InformationReward::traceBeam(const GridSnapshot& grid, const Eigen::Vector3d& origin_W,
                                    const Eigen::Vector3d& dir_W, bool record) {
  ranges_.clear();
  occupancy_.clear();
  double reach = 1.0;
  const double min_reach = config_.min_reach_probability;
  const bool claims = claims_active_;
  traverseRay(grid, origin_W, dir_W, config_.camera.max_range_m, [&](std::int64_t index, double t_in, double t_out) {
    // Known cells cannot become more certain (docs/planning.md, "Known cells").
    double o = rewardOccupancy(grid.occupancy[static_cast<std::size_t>(index)]);
    const bool uncertain = o > 0.0 && o < 1.0;
    if (uncertain && claims && claim_epoch_[static_cast<std::size_t>(index)] == epoch_) o = o < 0.5 ? 0.0 : 1.0;
    // Claims only change uncertain cells, so only those are recorded for the later views.
    if (record && uncertain) pending_.push_back(index);
    if (o > 0.0) {  // known free cells change nothing (docs/planning.md)
      ranges_.push_back(0.5 * (t_in + t_out));
      occupancy_.push_back(o);
      reach *= 1.0 - o;
    }
    return reach > min_reach;
  });
  const double max_range = std::max(config_.camera.max_range_m, ranges_.empty() ? 0.0 : ranges_.back());
  return csqmi_.evaluate(ranges_, occupancy_, max_range);
}

double InformationReward::beam(const GridSnapshot& grid, const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W) {
  claims_active_ = false;
  return traceBeam(grid, origin_W, dir_W, false);
}

double InformationReward::rewardOccupancy(double o) const {
  if (o <= config_.known_free_below) return 0.0;
  if (o >= config_.known_occupied_above) return 1.0;
  if (config_.observed_free_below > 0.0 && o != 0.5) return o < config_.observed_free_below ? 0.0 : 1.0;
  return o;
}

void InformationReward::uncertainCells(const GridSnapshot& grid, const ViewPose& pose, std::vector<std::int64_t>& out) const {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  for (const Eigen::Vector3d& d_B : camera_.directions_B()) {
    const Eigen::Vector3d d_W(c * d_B.x() - s * d_B.y(), s * d_B.x() + c * d_B.y(), d_B.z());
    double reach = 1.0;
    traverseRay(grid, pose.position_W, d_W, config_.camera.max_range_m, [&](std::int64_t index, double, double) {
      const double o = rewardOccupancy(grid.occupancy[static_cast<std::size_t>(index)]);
      if (o > 0.0 && o < 1.0) out.push_back(index);
      reach *= 1.0 - o;
      return reach > config_.min_reach_probability;
    });
  }
}

double InformationReward::viewInternal(const GridSnapshot& grid, const ViewPose& pose, bool record) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  double sum = 0.0;
  for (const Eigen::Vector3d& d_B : camera_.directions_B()) {
    const Eigen::Vector3d d_W(c * d_B.x() - s * d_B.y(), s * d_B.x() + c * d_B.y(), d_B.z());
    sum += traceBeam(grid, pose.position_W, d_W, record);
  }
  return sum;
}

double InformationReward::view(const GridSnapshot& grid, const ViewPose& pose) {
  claims_active_ = false;
  return viewInternal(grid, pose, false);
}

double InformationReward::sequence(const GridSnapshot& grid, std::span<const ViewPose> poses, std::vector<double>* gains,
                                   ViewPrefixCache* cache) {
  assert(static_cast<std::int64_t>(grid.occupancy.size()) == grid.size());
  if (gains) gains->clear();
  if (claim_epoch_.size() != grid.occupancy.size()) {
    claim_epoch_.assign(grid.occupancy.size(), 0);
    epoch_ = 0;
  }
  claims_active_ = true;
  // A fresh epoch per sequence avoids clearing the claim array; clear on wrap-around.
  static_assert(sizeof(epoch_) == 4);
  if (++epoch_ == 0) {
    std::fill(claim_epoch_.begin(), claim_epoch_.end(), 0);
    epoch_ = 1;
  }
  double total = 0.0;
  for (std::size_t v = 0; v < poses.size(); ++v) {
    const bool record = v + 1 < poses.size();
    const std::span<const ViewPose> prefix = poses.first(v + 1);
    double gain = 0.0;
    if (const ViewPrefixCache::Entry* hit = (record && cache) ? cache->find(prefix) : nullptr) {
      gain = hit->gain;
      for (std::int32_t index : hit->cells) claim_epoch_[static_cast<std::size_t>(index)] = epoch_;
    } else {
      pending_.clear();
      gain = viewInternal(grid, poses[v], record);
      for (std::int64_t index : pending_) claim_epoch_[static_cast<std::size_t>(index)] = epoch_;
      if (record && cache) cache->insert(prefix, gain, pending_);
    }
    total += gain;
    if (gains) gains->push_back(gain);
  }
  claims_active_ = false;
  return total;
}

}  // namespace murmur::planning

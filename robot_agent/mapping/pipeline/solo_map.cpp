#include "robot_agent/mapping/pipeline/solo_map.h"

#include <vector>

namespace murmur::mapping {

SoloMap::SoloMap(const FrameMapper::Config& config, std::uint16_t robot, std::uint16_t incarnation,
                 FrameMapper::TimeSource now_s)
    : store_(config.store), mapper_(config, robot, incarnation, std::move(now_s)) {}

FrameResult SoloMap::process(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W,
                             std::uint64_t seed) {
  FrameResult result = mapper_.process(image, robot_position_W, seed, store_);
  for (const SupportIncrement& s : result.support_increments) store_.addSupport(s.id, s.delta);
  for (const GaussianComponent& c : result.added) store_.insert(c);  // valid, fresh ids: FrameMapper checked
  return result;
}

InsertResult SoloMap::insert(std::span<const GaussianComponent> components, std::uint64_t seed) {
  InsertResult result;
  std::vector<GaussianComponent> stored;
  for (const GaussianComponent& c : components) {
    const GmmStore::Status s = store_.insert(c);
    if (s == GmmStore::Status::kDuplicateId) {
      ++result.duplicates;
    } else if (s != GmmStore::Status::kOk) {
      ++result.invalid;
    } else {
      ++result.inserted;
      stored.push_back(store_.find(c.id)->component);
    }
  }
  result.trace = mapper_.traceNew(stored, seed);
  return result;
}

bool SoloMap::raiseSupport(ComponentId id, float support, std::uint64_t seed) {
  const GmmStore::Entry* before = store_.find(id);
  if (before == nullptr) return false;
  const float from = before->component.support;
  if (!store_.setSupport(id, support)) return false;
  mapper_.traceRaise(store_.find(id)->component, from, seed);
  return true;
}

}  // namespace murmur::mapping

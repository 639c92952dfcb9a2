#include "robot_agent/sharing/map_outbox.h"

#include <algorithm>

namespace murmur::sharing {

MapOutbox::MapOutbox(Config config, double link_bytes_per_s)
    : config_(config), rate_bytes_per_s_(link_bytes_per_s * config.budget_fraction), tokens_(config.max_delta_bytes) {}

void MapOutbox::addComponents(const std::vector<mapping::GaussianComponent>& components) {
  for (const mapping::GaussianComponent& c : components) {
    component_index_[c.id] = popped_components_ + components_.size();
    components_.push_back(c);
  }
}

void MapOutbox::setOwnSupport(mapping::ComponentId id, float own_total) {
  // Not sent yet: the component itself carries the newest support.
  if (auto it = component_index_.find(id); it != component_index_.end()) {
    components_[it->second - popped_components_].support = own_total;
    return;
  }
  auto [it, inserted] = supports_.try_emplace(id, own_total);
  if (inserted) support_order_.push_back(id);
  else it->second = own_total;
}

std::size_t MapOutbox::pendingBytes() const {
  return components_.size() * kComponentBytes + support_order_.size() * kSupportBytes;
}

std::optional<TeamDelta> MapOutbox::next(double now_s) {
  if (components_.empty() && support_order_.empty()) return std::nullopt;
  const bool unlimited = rate_bytes_per_s_ <= 0.0;
  if (!unlimited) {
    if (last_s_ >= 0.0) tokens_ = std::min<double>(config_.max_delta_bytes, tokens_ + (now_s - last_s_) * rate_bytes_per_s_);
    last_s_ = now_s;
  }
  const double budget = unlimited ? 1e18 : tokens_;
  // Release only deltas worth their headers: wait until a minimum batch fits, unless the
  // link is unlimited.
  const double minimum = config_.overhead_bytes_per_delta + kComponentBytes + kOriginBytes;
  if (!unlimited && budget < minimum) return std::nullopt;

  TeamDelta delta;
  double bytes = config_.overhead_bytes_per_delta;
  const double limit = std::min<double>(budget, unlimited ? 1e18 : config_.max_delta_bytes);
  const std::size_t max_components = 8192;  // IDL bounds: 8192 components, 255 origins
  int origins = 0;
  while (!components_.empty() && delta.added.size() < max_components) {
    const mapping::GaussianComponent& c = components_.front();
    // Components of one frame share its sensor origin: the delta lists each origin once.
    const bool new_origin = delta.added.empty() || delta.added.back().origin_W != c.origin_W;
    if (new_origin && origins == 255) break;
    origins += new_origin ? 1 : 0;
    const double cost = kComponentBytes + (new_origin ? kOriginBytes : 0.0);
    if (unlimited ? bytes + cost > config_.max_delta_bytes * 64.0 : bytes + cost > limit) break;
    bytes += cost;
    delta.added.push_back(c);
    component_index_.erase(c.id);
    components_.pop_front();
    ++popped_components_;
  }
  std::vector<std::uint32_t> owners;  // (robot, incarnation) groups: at most 64 per delta (IDL bound)
  while (!support_order_.empty() && delta.supports.size() < 65536) {
    if (unlimited ? bytes + kSupportBytes > config_.max_delta_bytes * 64.0 : bytes + kSupportBytes > limit) break;
    const mapping::ComponentId id = support_order_.front();
    const std::uint32_t owner = static_cast<std::uint32_t>(id.value >> 32);
    if (std::find(owners.begin(), owners.end(), owner) == owners.end()) {
      if (owners.size() == 64) break;
      owners.push_back(owner);
    }
    support_order_.pop_front();
    delta.supports.push_back({id, supports_[id]});
    supports_.erase(id);
    bytes += kSupportBytes;
  }
  if (delta.added.empty() && delta.supports.empty()) return std::nullopt;
  if (!unlimited) tokens_ -= bytes;
  return delta;
}

}  // namespace murmur::sharing

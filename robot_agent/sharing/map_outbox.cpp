#include "robot_agent/sharing/map_outbox.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace murmur::sharing {

namespace {
constexpr std::size_t kMaxComponents = 8192;  // IDL bounds: 8192 components, 255 origins,
constexpr int kMaxOrigins = 255;              // 64 support batches of at most 16384 updates
constexpr std::size_t kMaxOwners = 64;
constexpr std::size_t kMaxUpdatesPerOwner = 16384;
constexpr std::size_t kMaxSupports = 65536;
}  // namespace

MapOutbox::MapOutbox(Config config, double link_bytes_per_s)
    : config_(config), rate_bytes_per_s_(link_bytes_per_s * config.budget_fraction), tokens_(config.max_delta_bytes) {}

void MapOutbox::addComponents(const std::vector<mapping::GaussianComponent>& components) {
  // A batch counts its frames from the first one that finds the fresh lane empty.
  if (components_.empty() && support_order_.empty() && !releasing_) frames_in_batch_ = 0;
  ++frames_in_batch_;
  frame_unseen_ = true;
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
  // Already queued: only the newest value matters.
  if (auto it = supports_.find(id); it != supports_.end()) {
    it->second = own_total;
    return;
  }
  // Close to what the team already holds: hold it until the next flush.
  if (auto sent = last_sent_.find(id); sent != last_sent_.end() && config_.support_min_relative_change > 0.0 &&
                                       std::abs(own_total - sent->second) <
                                           config_.support_min_relative_change * std::abs(sent->second)) {
    auto [held, inserted] = held_.try_emplace(id, own_total);
    if (inserted) held_order_.push_back(id);
    else held->second = own_total;
    ++sent_.supports_held;
    return;
  }
  held_.erase(id);  // superseded by this value (its place in held_order_ is skipped at the flush)
  supports_.emplace(id, own_total);
  support_order_.push_back(id);
}

void MapOutbox::flushHeld() {
  for (const mapping::ComponentId id : held_order_) {
    const auto it = held_.find(id);
    if (it == held_.end()) continue;
    if (supports_.emplace(id, it->second).second) support_order_.push_back(id);
  }
  held_.clear();
  held_order_.clear();
}

void MapOutbox::addBulk(std::uint32_t tag, const std::vector<mapping::GaussianComponent>& components,
                        const std::vector<SupportChange>& contributions, std::uint16_t contributor) {
  // One resend per tag: a newer request replaces what still waits (it is a superset).
  for (auto it = bulk_.begin(); it != bulk_.end();) {
    if (it->tag == tag) {
      bulk_bytes_ -= static_cast<std::size_t>(it->bytes);
      it = bulk_.erase(it);
    } else {
      ++it;
    }
  }
  const int limit = std::min(config_.bulk_chunk_bytes, config_.max_delta_bytes);
  auto push = [&](Chunk chunk) {
    bulk_bytes_ += static_cast<std::size_t>(chunk.bytes);
    bulk_.push_back(std::move(chunk));
  };
  // Components grouped by owner (robot, incarnation): a delta's ids share one owner.
  std::map<std::uint32_t, std::vector<const mapping::GaussianComponent*>> by_owner;
  for (const mapping::GaussianComponent& c : components) by_owner[static_cast<std::uint32_t>(c.id.value >> 32)].push_back(&c);
  for (const auto& [owner, list] : by_owner) {
    Chunk chunk{tag, config_.overhead_bytes_per_delta, {}};
    auto start = [&] {
      chunk = Chunk{tag, config_.overhead_bytes_per_delta, {}};
      chunk.delta.owner = static_cast<std::uint16_t>(owner >> 16);
      chunk.delta.owner_incarnation = static_cast<std::uint16_t>(owner & 0xffffU);
    };
    start();
    int origins = 0;
    for (const mapping::GaussianComponent* c : list) {
      bool new_origin = chunk.delta.added.empty() || chunk.delta.added.back().origin_W != c->origin_W;
      int cost = wire::kComponentBytes + (new_origin ? wire::kOriginBytes : 0);
      if (!chunk.delta.added.empty() && (chunk.bytes + cost > limit || (new_origin && origins == kMaxOrigins) ||
                                         chunk.delta.added.size() == kMaxComponents)) {
        push(std::move(chunk));
        start();
        origins = 0;
        new_origin = true;
        cost = wire::kComponentBytes + wire::kOriginBytes;
      }
      origins += new_origin ? 1 : 0;
      chunk.bytes += cost;
      chunk.delta.added.push_back(*c);
    }
    if (!chunk.delta.added.empty()) push(std::move(chunk));
  }
  // Contributions, in chunks of at most 64 owners.
  Chunk chunk{tag, config_.overhead_bytes_per_delta, {}};
  chunk.delta.contributor = contributor;
  std::vector<std::uint32_t> owners;
  for (const SupportChange& s : contributions) {
    const auto owner = static_cast<std::uint32_t>(s.id.value >> 32);
    const bool new_owner = std::find(owners.begin(), owners.end(), owner) == owners.end();
    if (!chunk.delta.supports.empty() &&
        (chunk.bytes + wire::kSupportBytes + wire::kBatchHeaderBytes > limit || (new_owner && owners.size() == kMaxOwners))) {
      push(std::move(chunk));
      chunk = Chunk{tag, config_.overhead_bytes_per_delta, {}};
      chunk.delta.contributor = contributor;
      owners.clear();
    }
    if (std::find(owners.begin(), owners.end(), owner) == owners.end()) {
      owners.push_back(owner);
      chunk.bytes += wire::kBatchHeaderBytes;
    }
    chunk.bytes += wire::kSupportBytes;
    chunk.delta.supports.push_back(s);
  }
  if (!chunk.delta.supports.empty()) push(std::move(chunk));
}

std::size_t MapOutbox::pendingBytes() const {
  return components_.size() * wire::kComponentBytes + (support_order_.size() + held_.size()) * wire::kSupportBytes + bulk_bytes_;
}

bool MapOutbox::freshDue(double now_s) const {
  if (components_.empty() && support_order_.empty()) return false;
  if (releasing_ || frames_in_batch_ >= config_.batch_frames) return true;
  // A batch that fills a delta (or an IDL bound) is worth its header now.
  const std::size_t bytes = components_.size() * wire::kComponentBytes + support_order_.size() * wire::kSupportBytes;
  if (bytes + static_cast<std::size_t>(config_.overhead_bytes_per_delta) >= static_cast<std::size_t>(config_.max_delta_bytes) ||
      components_.size() >= kMaxComponents || support_order_.size() >= kMaxUpdatesPerOwner)
    return true;
  // No frame for a while (or none ever): the robot is quiet, send what it has.
  return last_frame_s_ < 0.0 || now_s - last_frame_s_ >= config_.batch_idle_s;
}

std::optional<TeamDelta> MapOutbox::next(double now_s) {
  if (last_flush_s_ < 0.0) last_flush_s_ = now_s;
  if (now_s - last_flush_s_ >= config_.support_flush_period_s) {
    flushHeld();
    last_flush_s_ = now_s;
  }
  if (frame_unseen_) {
    last_frame_s_ = now_s;
    frame_unseen_ = false;
  }
  const bool fresh_waits = freshDue(now_s);
  if (!fresh_waits && bulk_.empty()) return std::nullopt;
  const bool unlimited = rate_bytes_per_s_ <= 0.0;
  if (!unlimited) {
    if (last_s_ >= 0.0) tokens_ = std::min<double>(config_.max_delta_bytes, tokens_ + (now_s - last_s_) * rate_bytes_per_s_);
    last_s_ = now_s;
  }
  const double budget = unlimited ? 1e18 : tokens_;
  if (!bulk_.empty() && (bulk_turn_ || !fresh_waits)) {
    // The bulk lane's turn: wait for its chunk to fit (fresh data waits at most one chunk).
    if (!unlimited && budget < bulk_.front().bytes) return std::nullopt;
    Chunk chunk = std::move(bulk_.front());
    bulk_.pop_front();
    bulk_bytes_ -= static_cast<std::size_t>(chunk.bytes);
    if (!unlimited) tokens_ -= chunk.bytes;
    bulk_turn_ = false;
    ++sent_.deltas;
    sent_.overhead_bytes += static_cast<std::uint64_t>(config_.overhead_bytes_per_delta);
    sent_.bulk_bytes += static_cast<std::uint64_t>(chunk.bytes - config_.overhead_bytes_per_delta);
    return std::move(chunk.delta);
  }
  if (!fresh_waits) return std::nullopt;
  double bytes = 0.0;
  std::optional<TeamDelta> delta = nextFresh(budget, unlimited, bytes);
  if (delta) {
    if (!unlimited) tokens_ -= bytes;
    bulk_turn_ = true;
    if (!releasing_) frames_in_batch_ = 0;  // frames from now on make the next batch
    releasing_ = !components_.empty() || !support_order_.empty();
  }
  return delta;
}

std::optional<TeamDelta> MapOutbox::nextFresh(double budget, bool unlimited, double& bytes) {
  // Release only deltas worth their headers: wait until a minimum batch fits, unless the
  // link is unlimited.
  const double minimum = config_.overhead_bytes_per_delta + wire::kComponentBytes + wire::kOriginBytes;
  if (!unlimited && budget < minimum) return std::nullopt;

  TeamDelta delta;
  bytes = config_.overhead_bytes_per_delta;
  const double limit = unlimited ? config_.max_delta_bytes * 64.0 : std::min<double>(budget, config_.max_delta_bytes);
  int origins = 0;
  while (!components_.empty() && delta.added.size() < kMaxComponents) {
    const mapping::GaussianComponent& c = components_.front();
    // Components of one frame share its sensor origin: the delta lists each origin once.
    const bool new_origin = delta.added.empty() || delta.added.back().origin_W != c.origin_W;
    if (new_origin && origins == kMaxOrigins) break;
    const double cost = wire::kComponentBytes + (new_origin ? wire::kOriginBytes : 0.0);
    if (bytes + cost > limit) break;
    origins += new_origin ? 1 : 0;
    bytes += cost;
    sent_.component_bytes += static_cast<std::uint64_t>(cost);
    last_sent_[c.id] = c.support;
    delta.added.push_back(c);
    component_index_.erase(c.id);
    components_.pop_front();
    ++popped_components_;
  }
  // (robot, incarnation) groups and their sizes: IDL bounds of 64 batches of 16384 updates.
  std::vector<std::pair<std::uint32_t, std::size_t>> owners;
  while (!support_order_.empty() && delta.supports.size() < kMaxSupports) {
    if (bytes + wire::kSupportBytes > limit) break;
    const mapping::ComponentId id = support_order_.front();
    const auto owner = static_cast<std::uint32_t>(id.value >> 32);
    auto group = std::find_if(owners.begin(), owners.end(), [&](const auto& o) { return o.first == owner; });
    if (group == owners.end()) {
      if (owners.size() == kMaxOwners) break;
      owners.emplace_back(owner, 0);
      group = owners.end() - 1;
      sent_.support_bytes += wire::kBatchHeaderBytes;
    }
    if (group->second == kMaxUpdatesPerOwner) break;
    ++group->second;
    support_order_.pop_front();
    const float value = supports_[id];
    delta.supports.push_back({id, value});
    last_sent_[id] = value;
    supports_.erase(id);
    bytes += wire::kSupportBytes;
    sent_.support_bytes += wire::kSupportBytes;
    ++sent_.supports;
  }
  if (delta.added.empty() && delta.supports.empty()) return std::nullopt;
  ++sent_.deltas;
  sent_.overhead_bytes += static_cast<std::uint64_t>(config_.overhead_bytes_per_delta);
  return delta;
}

}  // namespace murmur::sharing

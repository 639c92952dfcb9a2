#include "robot_agent/sharing/team_map_merger.h"

#include <algorithm>
#include <cmath>


namespace murmur::sharing {

const char* rejectName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kUnknownSender: return "unknown_sender";
    case RejectReason::kForeignId: return "foreign_id";
    case RejectReason::kNonFinite: return "non_finite";
    case RejectReason::kNotPositiveDefinite: return "not_positive_definite";
    case RejectReason::kBadSupport: return "bad_support";
    case RejectReason::kTooLarge: return "too_large";
    case RejectReason::kCount: break;
  }
  return "unknown";
}

TeamMapMerger::TeamMapMerger(Config config, std::uint16_t self, int team_size, std::uint16_t self_incarnation)
    : config_(config), self_(self), team_size_(team_size), self_incarnation_(self_incarnation) {}

std::vector<SupportChange> TeamMapMerger::contributionsOf(std::uint16_t robot) const {
  std::vector<SupportChange> out;
  ledger_.forEach([&](mapping::ComponentId id, std::uint16_t r, float value) {
    if (r == robot) out.push_back({id, value});
  });
  std::sort(out.begin(), out.end(), [](const SupportChange& a, const SupportChange& b) { return a.id < b.id; });
  return out;
}

std::vector<SupportChange> TeamMapMerger::recordOwnComponents(const std::vector<mapping::GaussianComponent>& components) {
  std::vector<SupportChange> totals;
  totals.reserve(components.size());
  for (const mapping::GaussianComponent& c : components) {
    ledger_.setContribution(c.id, self_, c.support);
    totals.push_back({c.id, ledger_.total(c.id)});
  }
  return totals;
}

std::vector<SupportChange> TeamMapMerger::recordOwnRaises(const std::vector<SupportChange>& raises) {
  std::vector<SupportChange> totals;
  totals.reserve(raises.size());
  for (const SupportChange& r : raises) {
    ledger_.addContribution(r.id, self_, r.support);
    totals.push_back({r.id, ledger_.total(r.id)});
  }
  return totals;
}

std::optional<RejectReason> TeamMapMerger::check(const mapping::GaussianComponent& c, std::uint16_t sender,
                                                 std::uint16_t incarnation) const {
  if (c.id.robot() != sender || c.id.incarnation() != incarnation) return RejectReason::kForeignId;
  if (!c.mean_W.allFinite() || !c.origin_W.allFinite() || !c.covariance.allFinite()) return RejectReason::kNonFinite;
  if (!std::isfinite(c.support) || c.support < 0.0F || c.support > config_.max_support) return RejectReason::kBadSupport;
  // Symmetric within float rounding, then a closed-form 3x3 Cholesky: every pivot > 0.
  const Eigen::Matrix3f& S = c.covariance;
  const float scale = S.cwiseAbs().maxCoeff();
  const float tol = 1e-5F * std::max(scale, 1e-12F);
  if (!(std::abs(S(0, 1) - S(1, 0)) <= tol && std::abs(S(0, 2) - S(2, 0)) <= tol && std::abs(S(1, 2) - S(2, 1)) <= tol))
    return RejectReason::kNotPositiveDefinite;
  const float d0 = S(0, 0);
  if (!(d0 > 0.0F)) return RejectReason::kNotPositiveDefinite;
  const float l10 = S(1, 0) / std::sqrt(d0);
  const float l20 = S(2, 0) / std::sqrt(d0);
  const float d1 = S(1, 1) - l10 * l10;
  if (!(d1 > 0.0F)) return RejectReason::kNotPositiveDefinite;
  const float l21 = (S(2, 1) - l20 * l10) / std::sqrt(d1);
  const float d2 = S(2, 2) - l20 * l20 - l21 * l21;
  if (!(d2 > 0.0F)) return RejectReason::kNotPositiveDefinite;
  return std::nullopt;
}

void TeamMapMerger::hold(mapping::ComponentId id, std::uint16_t robot, float support) {
  if (config_.max_held_updates == 0) {
    ++dropped_held_;
    return;
  }
  std::vector<Held>& list = held_[id];
  for (Held& h : list) {
    if (h.robot == robot) {  // coalesce: only the largest absolute value matters
      h.support = std::max(h.support, support);
      return;
    }
  }
  list.push_back({robot, support});
  held_order_.push_back(id);
  ++held_count_;
  while (held_count_ > static_cast<std::size_t>(config_.max_held_updates) && !held_order_.empty()) {
    const mapping::ComponentId oldest = held_order_.front();
    held_order_.pop_front();
    auto it = held_.find(oldest);
    if (it == held_.end() || it->second.empty()) continue;
    it->second.erase(it->second.begin());
    if (it->second.empty()) held_.erase(it);
    --held_count_;
    ++dropped_held_;
  }
}

MergeResult TeamMapMerger::merge(const TeamDelta& delta, const std::function<bool(mapping::ComponentId)>& known) {
  MergeResult result;
  auto reject = [&](RejectReason reason, const std::string& words) {
    ++result.rejected[static_cast<int>(reason)];
    if (result.first_reason.empty()) result.first_reason = std::string(rejectName(reason)) + ": " + words;
  };
  if (delta.sender == 0 || delta.sender > team_size_) {
    reject(RejectReason::kUnknownSender, "robot " + std::to_string(delta.sender) + " is not in the team");
    result.rejected_whole = true;
    return result;
  }
  if (delta.added.size() > static_cast<std::size_t>(config_.max_components_per_delta) ||
      delta.supports.size() > static_cast<std::size_t>(config_.max_supports_per_delta)) {
    reject(RejectReason::kTooLarge, std::to_string(delta.added.size()) + " components, " + std::to_string(delta.supports.size()) +
                                        " supports");
    result.rejected_whole = true;
    return result;
  }
  // Someone else's data is accepted only as a return of this robot's own older incarnations;
  // a return addressed to a third robot is not ours to judge (it judges it) and is skipped.
  const std::uint16_t owner = delta.ownerRobot();
  const std::uint16_t contributor = delta.contributorRobot();
  const bool components_for_other = owner != delta.sender && owner != self_;
  const bool supports_for_other = contributor != delta.sender && contributor != self_;
  const bool owner_ok = owner == delta.sender ||
                        (owner == self_ && delta.ownerIncarnation() >= 1 && delta.ownerIncarnation() < self_incarnation_);
  const bool contributor_ok = contributor == delta.sender || (contributor == self_ && self_incarnation_ > 1);
  if (components_for_other) result.not_addressed += static_cast<std::uint32_t>(delta.added.size());
  if (supports_for_other) result.not_addressed += static_cast<std::uint32_t>(delta.supports.size());
  // Ids new in this delta, ascending (a fresh delta's ids already are): a sorted vector
  // instead of a hash set, which cost an allocation per component.
  result.new_components.reserve(delta.added.size());
  std::vector<std::uint64_t>& arriving = arriving_;
  arriving.clear();
  auto isArriving = [&](mapping::ComponentId id) {
    if (!arriving.empty() && arriving.back() == id.value) return true;
    return std::binary_search(arriving.begin(), arriving.end(), id.value);
  };
  auto addArriving = [&](mapping::ComponentId id) {
    if (arriving.empty() || arriving.back() < id.value) arriving.push_back(id.value);
    else arriving.insert(std::lower_bound(arriving.begin(), arriving.end(), id.value), id.value);
  };
  for (const mapping::GaussianComponent& c : delta.added) {
    if (components_for_other) break;
    if (!owner_ok) {
      reject(RejectReason::kForeignId, "component " + std::to_string(c.id.value) + " of robot " + std::to_string(owner) +
                                           " sent by robot " + std::to_string(delta.sender));
      continue;
    }
    if (auto bad = check(c, owner, delta.ownerIncarnation())) {
      reject(*bad, "component " + std::to_string(c.id.value));
      continue;
    }
    ledger_.setContribution(c.id, owner, c.support);
    if (isArriving(c.id) || known(c.id)) {
      ++result.duplicates;
      result.support_totals.push_back({c.id, ledger_.total(c.id)});
      continue;
    }
    addArriving(c.id);
    // Updates that arrived before their component apply now.
    if (auto it = held_.empty() ? held_.end() : held_.find(c.id); it != held_.end()) {
      for (const Held& h : it->second) ledger_.setContribution(c.id, h.robot, h.support);
      result.released += static_cast<std::uint32_t>(it->second.size());
      held_count_ -= it->second.size();
      held_.erase(it);
    }
    mapping::GaussianComponent accepted = c;
    accepted.support = ledger_.total(c.id);
    result.new_components.push_back(accepted);
  }
  for (const SupportChange& s : delta.supports) {
    if (supports_for_other) break;
    if (!contributor_ok) {
      reject(RejectReason::kForeignId, "support of robot " + std::to_string(contributor) + " sent by robot " +
                                           std::to_string(delta.sender));
      continue;
    }
    if (!std::isfinite(s.support) || s.support < 0.0F || s.support > config_.max_support) {
      reject(RejectReason::kBadSupport, "support " + std::to_string(s.support) + " for " + std::to_string(s.id.value));
      continue;
    }
    if (s.id.robot() == 0 || s.id.robot() > team_size_) {
      reject(RejectReason::kForeignId, "support for a component of robot " + std::to_string(s.id.robot()));
      continue;
    }
    if (!known(s.id) && !isArriving(s.id)) {
      hold(s.id, contributor, s.support);
      ++result.held;
      continue;
    }
    if (ledger_.setContribution(s.id, contributor, s.support)) result.support_totals.push_back({s.id, ledger_.total(s.id)});
  }
  // New components carry their final totals (a support in the same delta may have raised them).
  for (mapping::GaussianComponent& c : result.new_components) c.support = ledger_.total(c.id);
  return result;
}

}  // namespace murmur::sharing

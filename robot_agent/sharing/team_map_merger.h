#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/config/config_issues.h"
#include "robot_agent/sharing/support_ledger.h"
#include "robot_agent/sharing/team_delta.h"

namespace murmur::sharing {

/// Why something a teammate sent was refused.
enum class RejectReason : int {
  kUnknownSender,       ///< sender outside the team
  kForeignId,           ///< a new component whose id does not belong to the sender
  kNonFinite,           ///< NaN or infinity in a component
  kNotPositiveDefinite, ///< covariance not symmetric positive definite
  kBadSupport,          ///< support negative, non-finite or beyond the bound
  kTooLarge,            ///< more entries than a delta may carry
  kCount
};

/// Name of a reject reason for logs and telemetry.
const char* rejectName(RejectReason reason);

/// What the caller must apply after a merge.
struct MergeResult {
  std::vector<mapping::GaussianComponent> new_components;  ///< insert (and ray trace) these; supports are totals
  std::vector<SupportChange> support_totals;               ///< set these totals in the store
  std::array<std::uint32_t, static_cast<int>(RejectReason::kCount)> rejected{};  ///< per reason, this delta
  std::uint32_t duplicates = 0;       ///< components already known (retransmissions)
  std::uint32_t held = 0;             ///< support updates held until their component arrives
  std::uint32_t released = 0;         ///< held updates applied now that their component arrived
  std::uint32_t not_addressed = 0;    ///< records of a return to another robot: skipped, not rejected
  bool rejected_whole = false;        ///< the delta was refused entirely
  std::string first_reason;           ///< words for the first rejection, for rate-limited logs
};

/// Merges teammates' map deltas into the robot's view of the team map (Sec. IV-C): validates
/// everything received, keeps supports as a grow-only ledger, holds support updates whose
/// component has not arrived yet (bounded), and tells the caller what to apply to its store.
/// Idempotent and order-independent. Pure; not thread-safe.
class TeamMapMerger {
 public:
  struct Config {
    float max_support = 1.0e7F;            ///< larger supports are refused
    int max_components_per_delta = 8192;   ///< matches the IDL bound
    int max_supports_per_delta = 65536;    ///< larger deltas are refused (the IDL bound)
    int max_held_updates = 200000;         ///< bound on updates waiting for their component

    template <class V>
    void visitFields(V& v) {
      v("max_support", max_support);
      v("max_components_per_delta", max_components_per_delta);
      v("max_supports_per_delta", max_supports_per_delta);
      v("max_held_updates", max_held_updates);
    }
    void validate(config::Issues& issues) const {
      issues.check(max_support > 0.0F, "max_support", "must be > 0");
      issues.check(max_components_per_delta > 0, "max_components_per_delta", "must be > 0");
      issues.check(max_supports_per_delta > 0, "max_supports_per_delta", "must be > 0");
      issues.check(max_held_updates >= 0, "max_held_updates", "must be >= 0");
    }
  };

  /// `self` is this robot in its incarnation `self_incarnation` (0 = unknown: returns of
  /// older incarnations' data are then refused); teammates are 1..team_size.
  TeamMapMerger(Config config, std::uint16_t self, int team_size, std::uint16_t self_incarnation = 0);

  /// Records the local robot's new components (their support is its own contribution).
  /// Returns the totals to keep in the store (equal to the supports unless teammates
  /// already contributed).
  std::vector<SupportChange> recordOwnComponents(const std::vector<mapping::GaussianComponent>& components);
  /// Records local support raises (deltas of the robot's own contribution); returns totals.
  std::vector<SupportChange> recordOwnRaises(const std::vector<SupportChange>& raises);
  /// The local robot's absolute contribution to `id` (what it sends in a SupportUpdate).
  float ownContribution(mapping::ComponentId id) const { return ledger_.contribution(id, self_); }

  /// Restores a contribution read from a checkpoint (merged by max, like any other).
  void restoreContribution(mapping::ComponentId id, std::uint16_t robot, float value) {
    ledger_.setContribution(id, robot, value);
  }
  /// Every contribution `robot` made, ascending id (for a catch-up or a return).
  std::vector<SupportChange> contributionsOf(std::uint16_t robot) const;

  /// Merges a teammate's delta. `known(id)` tells whether the store already has `id`. Data
  /// owned by or contributed by someone other than the sender is accepted only when it is
  /// this robot's own from an older incarnation, returned after a restart.
  MergeResult merge(const TeamDelta& delta, const std::function<bool(mapping::ComponentId)>& known);

  /// Checks one component a teammate sent (reason if bad).
  std::optional<RejectReason> check(const mapping::GaussianComponent& component, std::uint16_t sender,
                                    std::uint16_t incarnation) const;

  const SupportLedger& ledger() const { return ledger_; }
  std::size_t heldUpdates() const { return held_count_; }
  /// Updates dropped because the hold was full (oldest first).
  std::uint64_t droppedHeld() const { return dropped_held_; }

 private:
  struct Held {
    std::uint16_t robot;
    float support;
  };
  void hold(mapping::ComponentId id, std::uint16_t robot, float support);

  Config config_;
  std::uint16_t self_;
  int team_size_;
  std::uint16_t self_incarnation_;
  SupportLedger ledger_;
  std::unordered_map<mapping::ComponentId, std::vector<Held>> held_;
  std::deque<mapping::ComponentId> held_order_;  ///< arrival order, for dropping the oldest
  std::size_t held_count_ = 0;
  std::uint64_t dropped_held_ = 0;
  std::vector<std::uint64_t> arriving_;  ///< scratch of merge(): ids new in the delta, ascending
};

}  // namespace murmur::sharing

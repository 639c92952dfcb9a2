#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/sharing/store_checkpoint.h"
#include "robot_agent/sharing/store_digest.h"
#include "robot_agent/sharing/team_delta.h"
#include "robot_agent/sharing/team_map_merger.h"

namespace murmur::sharing {

/// A teammate's raise of a stored component's support: the component as it is now and its
/// support before (what the grid must ray trace: FrameMapper::traceRaise).
struct SupportRaise {
  mapping::GaussianComponent component;
  float from = 0.0F;
};

/// What applying the robot's own frame did.
struct OwnApplied {
  /// This robot's absolute contribution to each component the frame raised (its SupportUpdates).
  std::vector<SupportChange> own_supports;
};

/// What applying a teammate's delta did.
struct RemoteApplied {
  MergeResult merge;                                 ///< TeamMapMerger::merge's verdict
  std::vector<mapping::GaussianComponent> inserted;  ///< new to the store, as inserted (to ray trace)
  std::size_t own_inserted = 0;                      ///< of those, this robot's own (older incarnations, returned)
  std::size_t invalid = 0;                           ///< merged but refused by the store
  std::vector<SupportRaise> raises;                  ///< supports teammates raised, in the order applied
};

/// One robot's view of the team map (Sec. IV-C), the single owner of its state: the global GMM
/// (the team's components with the team's total supports), the grow-only ledger of who
/// contributed what (TeamMapMerger), and the store's digests, kept incrementally. Every write
/// to the store goes through here: the robot's own frames (new components, support increments)
/// and teammates' deltas. What the grid must ray trace comes back to the caller. Pure; not
/// thread-safe.
class TeamMap {
 public:
  TeamMap(const mapping::GmmStore::Config& store, const TeamMapMerger::Config& merge, std::uint16_t robot, int team_size,
          std::uint16_t incarnation);

  /// Applies the robot's own evidence of one frame: its new components (valid, fresh ids) and
  /// the support it adds to stored ones; the store then holds the team totals.
  OwnApplied applyOwn(std::span<const mapping::GaussianComponent> added,
                      std::span<const mapping::SupportIncrement> increments);
  /// Merges a teammate's delta (TeamMapMerger::merge) and applies what it accepted.
  RemoteApplied applyRemote(const TeamDelta& delta);
  /// Restores a checkpoint of this robot: its contributions, then its components (returned as
  /// inserted, to ray trace), supports set to the ledger's totals.
  std::vector<mapping::GaussianComponent> restore(const Checkpoint& checkpoint);

  /// Components of `owner`, ascending id, each with its support set to `owner`'s own contribution.
  std::vector<mapping::GaussianComponent> componentsOf(std::uint16_t owner) const;
  /// Every contribution `robot` made, ascending id.
  std::vector<SupportChange> contributionsOf(std::uint16_t robot) const { return merger_.contributionsOf(robot); }
  /// Every component and every contribution, for a checkpoint.
  void exportTo(Checkpoint& checkpoint) const;

  const mapping::GmmStore& store() const { return store_; }
  const SupportLedger& ledger() const { return merger_.ledger(); }
  /// Order-independent digest of the store (count, value), supports included.
  std::pair<std::uint64_t, std::uint64_t> digest() const { return {digest_.count(), digest_.value()}; }
  /// The same digest recomputed by a full scan (tests).
  std::pair<std::uint64_t, std::uint64_t> scanDigest() const;
  /// Digests of each owner's components without supports, by owner.
  const std::map<std::uint16_t, StoreDigest>& shapes() const { return shapes_; }

 private:
  /// Sets a stored component's support to `total`; the support before if it changed.
  std::optional<float> keepTotal(mapping::ComponentId id, float total);
  /// Brings the digests up to date with the store's entry for `id`.
  void touch(mapping::ComponentId id);

  std::uint16_t robot_;
  mapping::GmmStore store_;
  TeamMapMerger merger_;
  StoreDigest digest_;                                            ///< the whole store, supports included
  std::unordered_map<mapping::ComponentId, std::uint64_t> hash_;  ///< each stored component's digest hash
  std::map<std::uint16_t, StoreDigest> shapes_;                   ///< per owner, without supports
};

}  // namespace murmur::sharing

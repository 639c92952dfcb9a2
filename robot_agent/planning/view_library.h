#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/planning/camera_model.h"
#include "robot_agent/planning/grid_snapshot.h"
#include "robot_agent/planning/information_reward.h"
#include "robot_agent/planning/safe_set.h"

namespace murmur::planning {

/// Globally unique view id, laid out like mapping::ComponentId: robot (16 bits) |
/// incarnation (16 bits) | counter (32 bits). Never reused.
struct ViewId {
  std::uint64_t value = 0;  ///< the packed id

  /// Packs the three fields.
  static constexpr ViewId make(std::uint16_t robot, std::uint16_t incarnation, std::uint32_t counter) {
    return ViewId{(std::uint64_t{robot} << 48) | (std::uint64_t{incarnation} << 32) | counter};
  }
  /// Robot that created the view.
  constexpr std::uint16_t robot() const { return static_cast<std::uint16_t>(value >> 48); }
  /// Its incarnation (a restarted robot takes a new one).
  constexpr std::uint16_t incarnation() const { return static_cast<std::uint16_t>(value >> 32); }
  /// Per-incarnation counter.
  constexpr std::uint32_t counter() const { return static_cast<std::uint32_t>(value); }
  /// Equality and order of the packed values.
  friend constexpr bool operator==(ViewId a, ViewId b) { return a.value == b.value; }
  /// See operator==.
  friend constexpr bool operator<(ViewId a, ViewId b) { return a.value < b.value; }
};

/// One informative view of the library (Sec. V-D): pose in W and its R_inf when last evaluated.
struct LibraryView {
  ViewId id;      ///< unique id (creator robot, incarnation, counter)
  ViewPose pose;  ///< camera position and yaw, frame W
  double gain_nats = 0.0;  ///< CSQMI in nats (the DDS adapter converts to idl's gain_bits)
  /// Exact equality of id, pose and gain.
  friend bool operator==(const LibraryView& a, const LibraryView& b) {
    return a.id == b.id && a.pose.position_W == b.pose.position_W && a.pose.yaw_rad == b.pose.yaw_rad &&
           a.gain_nats == b.gain_nats;
  }
};

/// Changes to a view library, as idl/view_delta.idl's ViewDelta: every entry is versioned by
/// (stamp_ns, robot) of the delta that carries it.
struct ViewLibraryDelta {
  std::uint16_t robot = 0;        ///< writer
  std::uint16_t incarnation = 0;  ///< writer's incarnation
  std::uint32_t seq = 0;          ///< per incarnation, from 1; 0 for an empty delta
  std::uint64_t stamp_ns = 0;     ///< simulated time of the change
  std::vector<LibraryView> upsert;  ///< added or re-evaluated views
  std::vector<ViewId> removed;      ///< views that fell below eps_view
  /// True if there is nothing to send.
  bool empty() const { return upsert.empty() && removed.empty(); }
  /// Takes `earlier`'s entries in front of this delta's, so that one delta carries both
  /// instants' changes; this delta's seq and stamp stay unless it has none.
  void prepend(const ViewLibraryDelta& earlier) {
    upsert.insert(upsert.begin(), earlier.upsert.begin(), earlier.upsert.end());
    removed.insert(removed.begin(), earlier.removed.begin(), earlier.removed.end());
    if (seq == 0) seq = earlier.seq;
    if (stamp_ns == 0) stamp_ns = earlier.stamp_ns;
  }
};

/// The library of informative views of Sec. V-D, Algorithm 1, and its replicated state. Each
/// id holds one record, live or removed (a tombstone), with its version (stamp_ns, writer,
/// removed); merging keeps the greater version, compared in that order (then by content), so
/// removal wins over an update of the same stamp and writer, and merge is idempotent,
/// commutative and associative (docs/planning.md). Not thread-safe.
class ViewLibrary {
 public:
  struct Config {
    double eps_view_nats = 3.0;        ///< views below this gain are removed or not accepted
    double eps_novelty_nats = 3.0;     ///< a candidate must add this much over its nearby views
    int n_budget = 64;                 ///< view evaluations per update, re-evaluations included
    double view_margin_m = 1.0;        ///< a view is "in the local map" this far inside every face
    double novelty_radius_m = 5.0;     ///< views within this distance are "nearby" (camera range)
    int max_novelty_views = 8;         ///< nearest nearby views used in the novelty check
    double min_relative_change = 0.1;  ///< re-evaluated gains that moved less are not republished
    double visit_radius_m = 0.5;       ///< a robot this close to a view ...
    double visit_yaw_rad = 0.6;        ///< ... and facing within this of its yaw has taken it (consumeVisited)

    template <class V>
    void visitFields(V& v) {
      v("eps_view_nats", eps_view_nats);
      v("eps_novelty_nats", eps_novelty_nats);
      v("n_budget", n_budget);
      v("view_margin_m", view_margin_m);
      v("novelty_radius_m", novelty_radius_m);
      v("max_novelty_views", max_novelty_views);
      v("min_relative_change", min_relative_change);
      v("visit_radius_m", visit_radius_m);
      v("visit_yaw_rad", visit_yaw_rad);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const;
  };

  /// Counters of one update().
  struct UpdateStats {
    int removed_below_threshold = 0;  ///< line 2-5, plus re-evaluated views that fell below
    int reevaluated = 0;              ///< views in the local map evaluated again (line 8)
    int republished = 0;              ///< of those, changed by more than min_relative_change
    int sampled = 0;                  ///< candidates evaluated (line 11)
    int rejected_low = 0;             ///< candidates below eps_view
    int rejected_novelty = 0;         ///< candidates below eps_novelty over nearby views
    int rejected_visited = 0;         ///< candidates at a pose this robot already took
    int accepted = 0;                 ///< candidates added
  };

  /// One record per id (live or tombstone), as merged.
  struct Record {
    LibraryView view;            ///< the view (only the id for a tombstone)
    std::uint64_t stamp_ns = 0;  ///< stamp of the write that set it
    std::uint16_t writer = 0;    ///< robot of that write
    bool removed = false;        ///< tombstone
    /// Exact equality of every field.
    friend bool operator==(const Record&, const Record&) = default;
  };

  /// Outcome of the novelty check of one candidate.
  struct CandidateCheck {
    double gain_nats = 0.0;     ///< R_inf of the candidate alone
    double novelty_nats = 0.0;  ///< R_inf(nearby + candidate) - R_inf(nearby)
    int nearby_views = 0;       ///< views the novelty was measured against
    bool accepted = false;      ///< gain >= eps_view and novelty >= eps_novelty
  };

  /// An empty library of the robot `robot`, incarnation `incarnation` (ids it creates).
  ViewLibrary(Config config, std::uint16_t robot, std::uint16_t incarnation);

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// Algorithm 1 on the local grid (with `safe` updated on it): drops views below eps_view,
  /// re-evaluates views in the local map, samples candidates in safe cells of the local map up
  /// to n_budget evaluations, keeps the novel ones. Returns the changes made, stamped stamp_ns.
  ViewLibraryDelta update(const GridSnapshot& grid, const SafeSet& safe, InformationReward& information,
                          std::uint64_t stamp_ns, std::mt19937_64& rng, UpdateStats* stats = nullptr);
  /// Novelty check of `pose` against the live views in the local map within novelty_radius_m.
  CandidateCheck checkCandidate(const GridSnapshot& grid, InformationReward& information, const ViewPose& pose) const;
  /// Removes the live views that one of `poses` takes (within visit_radius_m, facing within
  /// visit_yaw_rad): what they promised was seen from there, or cannot be seen from there (a
  /// grid cell the sensor never resolves). The poses are kept, so no candidate taken from them
  /// is accepted again. Returns the removals, stamped stamp_ns.
  ViewLibraryDelta consumeVisited(const std::vector<ViewPose>& poses, std::uint64_t stamp_ns);
  /// True when `pose` lies within the visit tolerances of a pose consumeVisited took a view at.
  bool visited(const ViewPose& pose) const;
  /// Merges a teammate's (or any) delta; returns the number of records that changed.
  int merge(const ViewLibraryDelta& delta);

  /// Number of live views.
  std::size_t size() const;
  /// Live views in id order.
  std::vector<LibraryView> views() const;
  /// All records (live and tombstones) in id order.
  std::vector<Record> records() const;
  /// The live view with this id, if any.
  std::optional<LibraryView> find(ViewId id) const;
  /// Live views whose position lies in the box [min_W, max_W].
  std::vector<LibraryView> viewsInBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) const;
  /// Up to k live views outside the box, nearest to it (Euclidean distance to the box) first.
  std::vector<LibraryView> nearestOutsideBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                                             std::size_t k) const;

 private:
  bool apply(const Record& record);
  bool inLocalMap(const GridSnapshot& grid, const Eigen::Vector3d& p_W) const;
  std::vector<const LibraryView*> nearbyViews(const GridSnapshot& grid, const Eigen::Vector3d& p_W) const;

  Config config_;
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  std::uint32_t next_counter_ = 1;
  std::uint32_t next_seq_ = 1;
  std::map<std::uint64_t, Record> records_;  // ordered: deterministic iteration
  std::vector<ViewPose> taken_;              // poses of views consumeVisited removed (local, not replicated)
};

}  // namespace murmur::planning

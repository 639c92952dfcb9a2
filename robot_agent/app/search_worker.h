#pragma once

#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <span>
#include <stop_token>
#include <vector>

#include "common/motion/poly_trajectory.h"
#include "common/sensor/depth_image.h"
#include "robot_agent/app/planning_section.h"
#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/grid_snapshot.h"
#include "robot_agent/planning/own_evidence.h"
#include "robot_agent/planning/travel_graph.h"
#include "robot_agent/planning/view_library.h"

namespace murmur::robot_agent {

/// A search's result and the safe set it was decided on (the escape planner's when that search
/// ran: the planner's radius had no safe plan). `safe` lives in the worker's state: valid until
/// the next search starts.
struct Searched {
  planning::PlanResult result;
  const planning::SafeSet* safe = nullptr;  ///< nullptr: no search ran
  bool escape = false;                      ///< `result` is the escape search's
};

/// What one search starts from.
struct SearchRequest {
  motion::FlatState start;
  double start_s = 0.0;  ///< simulated time at `start`
  std::uint64_t seed = 0;
  std::optional<planning::LeaveRegion> leave;       ///< the stall ball its actions must leave
  std::vector<Eigen::Vector3d> outside_frontiers_W;  ///< E4: the team map's frontiers
};

/// A place a teammate's body has been (a sensor origin of its map), for the roadmap: trail
/// `trail` (robot and incarnation), `order` increasing along it.
struct TeamPlace {
  std::uint32_t trail = 0;
  std::uint64_t order = 0;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
};

/// Runs the planner's searches, now or on a worker thread, and owns what a search reads and
/// changes: the planner and its escape twin, the view library, the roadmap and the robot's own
/// evidence. A search started with start() takes that state with it (the worker thread owns it,
/// by type) and take() gives it back with the result; what arrives meanwhile (teammates' views
/// and places, own frames) is held and applied then. The grid it searches is a shared, const
/// snapshot. Destroying the worker asks a running search to stop and waits for it.
class SearchWorker {
 public:
  SearchWorker(const PlanningSection& config, std::uint16_t robot, std::uint16_t incarnation);
  ~SearchWorker();
  SearchWorker(const SearchWorker&) = delete;
  SearchWorker& operator=(const SearchWorker&) = delete;

  /// True while a search runs on the worker thread.
  bool busy() const { return state_ == nullptr; }
  /// The search of `request` on `snapshot`, now.
  Searched run(const planning::GridSnapshot& snapshot, const SearchRequest& request);
  /// Starts the search of `request` on `snapshot` on the worker thread. Not while busy.
  void start(std::shared_ptr<const planning::GridSnapshot> snapshot, SearchRequest request);
  /// The result of the search start() began (waiting for it), with what was held applied.
  Searched take();

  /// Merges a teammate's view delta (held while busy).
  void mergeViews(const planning::ViewLibraryDelta& delta);
  /// Adds teammates' places to the roadmap (held while busy).
  void addPlaces(std::span<const TeamPlace> places);
  /// Adds a place of the robot's own trail to the roadmap (held while busy).
  void addOwnPlace(const Eigen::Vector3d& p_W);
  /// Takes an own depth frame (the body at body_W, its launch site free when `launch`) into the
  /// robot's own evidence (held while busy).
  void observe(const sensor::DepthImage& frame, const Eigen::Vector3d& body_W, double now_s, bool launch);

  /// True if `result`'s first action still keeps the robot's own evidence at now_s, frames held
  /// during its search included (always true without confirm_with_own_evidence or a plan). A
  /// search started ahead decided on evidence up to plan_ahead_s old. Not while busy.
  bool stillConfirmed(const planning::PlanResult& result, double now_s) const;
  /// True if the robot's own evidence at now_s confirms `segment`, a flight from rest to rest
  /// (a retreat), under planning::confirmsWayBack (always true without
  /// confirm_with_own_evidence). Not while busy.
  bool confirmsWayBack(const motion::PolySegment& segment, double now_s) const;

  /// The state, only while not busy.
  planning::ViewLibrary& library();
  const planning::ViewLibrary& library() const;
  const planning::TravelGraph& roadmap() const;
  const planning::InformationReward& information() const;
  /// Marks the cells `pose`'s beams leave uncertain in `snapshot` (while not busy).
  void uncertainCells(const planning::GridSnapshot& snapshot, const planning::ViewPose& pose, std::vector<std::int64_t>& out);

 private:
  struct State;
  struct HeldFrame {
    std::vector<std::uint16_t> depth_mm;
    sensor::DepthImage image;
    Eigen::Vector3d body_W;
    double now_s = 0.0;
    bool launch = false;
  };
  using Finished = std::pair<Searched, std::unique_ptr<State>>;
  static Searched search(State& state, const PlanningSection& config, const planning::GridSnapshot& snapshot,
                         const SearchRequest& request, std::stop_token stop);
  void applyHeld();

  PlanningSection config_;
  std::unique_ptr<State> state_;  ///< nullptr while the worker thread owns it
  std::future<Finished> running_;
  std::stop_source stop_;
  std::vector<planning::ViewLibraryDelta> held_views_;
  std::vector<TeamPlace> held_places_;
  std::vector<Eigen::Vector3d> held_own_places_;
  std::vector<HeldFrame> held_frames_;
  std::uint64_t own_places_ = 0;  ///< order along the own trail
};

}  // namespace murmur::robot_agent

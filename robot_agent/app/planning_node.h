#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "common/motion/poly_trajectory.h"
#include "common/sensor/depth_image.h"
#include "robot_agent/app/planner_view.h"
#include "robot_agent/app/planning_section.h"
#include "robot_agent/app/search_worker.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/planning/contact_map.h"
#include "robot_agent/planning/plan_supervisor.h"
#include "robot_agent/planning/view_library.h"

namespace murmur::robot_agent {

/// What one replan decided.
struct ReplanOutcome {
  planning::PlannerStatus status;
  std::optional<motion::PolyTrajectory> command;  ///< new trajectory to send (none: keep the last one)
  planning::ViewLibraryDelta view_delta;
  double reward = 0.0;
  double information_nats = 0.0;  ///< R_inf of the plan
  double distance_gain_m = 0.0;   ///< R_dist of the plan (before alpha)
  std::vector<int> actions;       ///< primitive indices of the plan
  std::int64_t iterations = 0;
  bool pending = false;  ///< a replan started on the worker: its outcome comes from a later call
  bool stuck = false;    ///< no new plan for PlanningSection::give_up_after_s: the robot cannot move on
  bool retreat = false;  ///< `command` is a retreat along the trail (no safe plan ahead)
  double retrace_m = 0.0;  ///< with retreat: > 0 when it retraces this much of the trail's path
  bool brake = false;    ///< `command` is a stop: no new plan while flying
  bool escape = false;   ///< `command` is a plan of the escape search (nothing was safe at the planner's radius)
  bool pinned = false;   ///< stopped give_up_after_hits times at this spot: stuck, and no command
  /// The search started ahead found a plan whose first action the robot's own newer frames
  /// veto (SearchWorker::stillConfirmed); this outcome is a search from now instead.
  bool vetoed = false;
  /// The search this outcome comes from had to leave the stall ball (PlanningSection::stall_after_s).
  std::optional<planning::LeaveRegion> left = std::nullopt;
  planning::SupervisorState state = planning::SupervisorState::kExploring;  ///< as the supervisor decided
};

/// One robot's planner side (Sec. V), the adapter between the robot's loop and the planning
/// cores: the planner's view of the local grid (PlannerView), the searches (SearchWorker, on a
/// worker thread with plan_ahead_s > 0), the rules around them (planning::PlanSupervisor), the
/// bumper (planning::ContactMap) and the plan being flown. Simulated time is passed in. Not
/// thread-safe: one caller.
class PlanningNode {
 public:
  using TeamPlace = robot_agent::TeamPlace;

  PlanningNode(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid, std::uint16_t robot,
               std::uint16_t incarnation, std::uint64_t seed);

  /// True when replan() has work at now_s: start the next replan (plan_ahead_s before the
  /// current action ends, or at its end), or take the one running on the worker.
  bool dueAt(double now_s) const;
  /// True while a search runs on the worker (the next replan() takes its outcome).
  bool searching() const { return pending_.has_value(); }
  /// Replans from the robot's state (true position; velocity from the last plan). Ahead of the
  /// action's end it only starts the search from the state the plan reaches then (`pending`);
  /// at the end it returns that search's outcome, waiting for the worker if needed.
  /// `outside_frontiers_W`: the team map's frontiers for a search this call starts (E4 over the
  /// global grid; ExplorationPlanner::plan).
  ReplanOutcome replan(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W, double yaw_rad, double now_s,
                       std::vector<Eigen::Vector3d> outside_frontiers_W = {});
  /// True when the planner settled world cell `cell` (cell centre (cell + 0.5) x resolution) as
  /// unresolvable (settle_unresolved): it counts as known, also for the team map's frontiers.
  bool settled(const Eigen::Vector3i& cell) const { return view_.settled(cell); }
  /// Merges a teammate's view delta (held while a search runs, merged when it ends).
  void mergeViews(const planning::ViewLibraryDelta& delta);
  /// Adds teammates' places to the roadmap (held while a search runs).
  void addTeamPlaces(std::span<const TeamPlace> places) { worker_.addPlaces(places); }
  /// Takes one of the robot's own depth frames (at now_s, the body at body_W) into its own
  /// evidence (held while a search runs).
  void observe(const sensor::DepthImage& frame, const Eigen::Vector3d& body_W, double now_s) {
    worker_.observe(frame, body_W, now_s, !view_.launch().has_value());
  }

  /// What the robot ran into so far.
  const planning::ContactMap& contacts() const { return contacts_; }
  /// Live views of the library (as of the last finished replan).
  std::size_t views() const { return views_; }
  const std::optional<motion::PolyTrajectory>& currentPlan() const { return plan_; }
  /// The planner's view of the last replan's grid (known free carved, fence applied).
  const planning::GridSnapshot& snapshot() const { return *snapshot_; }
  /// Waits for a search running on the worker and drops its outcome (the end of a run), so that
  /// library() and roadmap() may be read.
  void finishSearch() {
    if (!pending_) return;
    worker_.take();
    pending_.reset();
  }
  /// The view library and the roadmap; only while no search runs (finishSearch()).
  const planning::ViewLibrary& library() const { return worker_.library(); }
  const planning::TravelGraph& roadmap() const { return worker_.roadmap(); }

 private:
  /// The search started ahead of time.
  struct Pending {
    double start_s = 0.0;
    std::optional<planning::LeaveRegion> leave;  ///< the ball its search had to leave
  };

  /// The plan's state at now_s while the body flies it: within kStalePlanM of it and not found
  /// stopped short of it at this replan.
  std::optional<motion::FlatState> onPlan(double now_s) const;
  motion::FlatState startState(const Eigen::Vector3d& position_W, double yaw_rad, double now_s) const;
  /// The planner's view of `grid` for the next search, with the cells the robot's own view
  /// leaves uncertain settled (settle_unresolved).
  void prepareSnapshot(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W, double yaw_rad);
  /// Removes the library's views the robot took since the last call (along the plan it flew
  /// and at its true pose now).
  planning::ViewLibraryDelta consumeVisitedViews(const Eigen::Vector3d& position_W, double yaw_rad, double now_s);
  /// Carries out the supervisor's decision on a finished search.
  ReplanOutcome finish(Searched searched, double now_s, const std::optional<planning::LeaveRegion>& left);
  /// True when the rest of the plan being flown, from now_s, comes closer than `safe`'s
  /// collision radius to an obstacle or unknown cell of its grid, and a cell closer than the
  /// robot is now (or leaves the grid).
  bool planLeadsCloser(const planning::SafeSet& safe, double now_s) const;
  /// Where to fly when nothing ahead is safe: straight back off a contact the robot is still
  /// at, else back along its trail; nullopt if neither is free. A trail retreat must also
  /// retrace the trail (within kRetraceToleranceM of it) or keep the robot's own evidence at
  /// now_s (SearchWorker::confirmsWayBack): it flies with its yaw held, sideways or backwards,
  /// past what the camera may never have faced.
  std::optional<Eigen::Vector3d> retreatTarget(double now_s) const;
  /// A flight back when nothing ahead is safe.
  struct RetreatFlight {
    motion::PolyTrajectory trajectory;
    double retrace_m = 0.0;  ///< > 0: a retrace of the trail, of this much path
  };
  /// The flight back, starting at now_s: to retreatTarget(), or, with none, retracing the
  /// trail (PlanningSection::retrace_m); nullopt if neither exists.
  std::optional<RetreatFlight> retreatFlight(double now_s) const;

  /// A retreat chord this close to the trail everywhere retraces it (half a grid cell).
  static constexpr double kRetraceToleranceM = 0.05;

  PlanningSection config_;
  PlannerView view_;
  SearchWorker worker_;
  planning::PlanSupervisor supervisor_;
  planning::ContactMap contacts_;  ///< what the robot ran into
  std::shared_ptr<const planning::GridSnapshot> snapshot_;  ///< the last search's grid (shared with the worker)
  std::optional<motion::PolyTrajectory> plan_;
  double replan_at_s_ = -1.0;
  Eigen::Vector3d position_W_ = Eigen::Vector3d::Zero();  ///< true pose at the last replan
  double yaw_rad_ = 0.0;
  bool stopped_ = false;  ///< the last replan found the body stopped short of plan_ (the bumper)
  std::vector<Eigen::Vector3d> retreat_starts_W_;  ///< where retreats started since the last plan
  std::deque<Eigen::Vector3d> retrace_starts_W_;   ///< where the last retraces started (kMaxRetraceStarts)
  static constexpr std::size_t kMaxRetraceStarts = 32;
  static constexpr double kMinRetraceSegmentS = 0.5;  ///< the shortest leg of a retrace
  std::optional<Eigen::Vector3d> pinned_W_;        ///< where the robot was stopped give_up_after_hits times
  std::uint64_t seed_;
  std::uint64_t replans_ = 0;
  std::size_t views_ = 0;
  double visits_checked_s_ = -1.0;  ///< consumeVisitedViews covered the flight up to here
  std::optional<Pending> pending_;
  std::vector<std::int64_t> scratch_cells_;
};

}  // namespace murmur::robot_agent

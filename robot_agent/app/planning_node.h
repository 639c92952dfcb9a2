#pragma once

#include <cstdint>
#include <deque>
#include <future>
#include <optional>
#include <random>
#include <span>
#include <unordered_set>

#include "common/motion/poly_trajectory.h"
#include "common/sensor/depth_image.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/planning/contact_map.h"
#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/grid_snapshot_builder.h"
#include "robot_agent/planning/own_evidence.h"
#include "robot_agent/planning/travel_graph.h"
#include "robot_agent/planning/view_library.h"

namespace murmur::robot_agent {

/// The `planning` section: the planner plus when to replan.
struct PlanningSection {
  bool enabled = true;                    ///< plan and fly (false: hover and only map)
  planning::ExplorationPlanner::Config planner;
  double start_free_radius_m = 0.75;      ///< the launch site is clear (world_sim starts robots 0.8 m from anything): free around the first position
  double trail_free_radius_m = 0.3;       ///< the robot's body (0.3 m sphere) swept along its trail is free space
  int trail_length = 600;                 ///< past positions kept free in the planner's view
  /// Start each replan this long before the current action ends, on a worker thread, from the
  /// state the plan reaches then; its plan takes over exactly at that end (deterministic in
  /// simulated time, and mapping goes on meanwhile). 0: plan at the end, holding the tick.
  double plan_ahead_s = 0.5;
  /// The region to explore (frame W): cells outside count as obstacles, so robots neither fly
  /// out of an open-topped building nor value what lies beyond. Off when min > max.
  /// Cells the camera has just looked at (beams of the robot's own pose at a replan) that stay
  /// uncertain count as occupied from then on: the sensor cannot resolve them (surface cells
  /// that hits and grazing misses keep undecided, and what lies behind them), so views that
  /// promise them would keep the team exploring forever.
  bool settle_unresolved = true;
  /// A robot can end up closer to a surface than the planner's collision radius (it saw the
  /// surface only on arrival); then no plan is safe and it would hover there forever. Such a
  /// replan searches again with this smaller radius (still above the body's), to move away.
  /// 0: off.
  double escape_collision_radius_m = 0.35;
  /// The escape search's actions keep the clearance the robot has (up to the planner's radius):
  /// it moves away, never along or towards a surface at the smaller radius, which is too
  /// close for the body once cell centres are allowed for (0.3 m + two half cell diagonals).
  /// Off by default: a robot at a local maximum of clearance below the planner's radius (a
  /// narrow passage) can then only turn in place, and the solo test's robot did so for 100 s.
  bool escape_never_closer = false;
  /// Obstacles the robot ran into without its map holding them: every cell that could hold
  /// what stopped it counts as occupied (planning::ContactMap), so it never touches it again.
  planning::ContactMap::Config bumper;
  /// A robot whose every replan has failed (no safe plan, escape included) for this long,
  /// simulated s, cannot move on: ReplanOutcome::stuck tells the robot to report that it is
  /// done rather than keep the whole team's run waiting. A later plan clears it. 0: never.
  double give_up_after_s = 30.0;
  /// When nothing is safe (escape included) and the robot is not flying a plan: fly straight back
  /// this far along its own trail (known free), at rest at both ends, in retreat_duration_s,
  /// then plan again from there. 0: off. (Still at a contact, it first backs straight off by
  /// bumper.back_off_m, in the same time.)
  double retreat_m = 0.5;
  double retreat_duration_s = 3.0;
  /// A robot stopped this many times at one spot (any way; bumper.stale_m) cannot get free
  /// without hitting something again: it stops commanding motion and reports that it cannot
  /// move on (ReplanOutcome::pinned). 0: never.
  int give_up_after_hits = 3;
  /// Stall watchdog: a robot whose plans have kept it within stall_radius_m of one point,
  /// facing within stall_yaw_rad of one way, for stall_after_s simulated s while it still had
  /// something to explore (a hover chosen again and again) must leave: its searches allow no
  /// action that starts and ends inside that ball (planning::LeaveRegion) until it has left.
  /// If nothing can leave, the replan has no safe plan (retreat, then give_up_after_s). Turning
  /// in place to look around is not a stall. 0: off.
  double stall_after_s = 10.0;
  double stall_radius_m = 0.25;
  double stall_yaw_rad = 0.3;
  Eigen::Vector3d geofence_min_m{1.0, 1.0, 1.0};
  Eigen::Vector3d geofence_max_m{-1.0, -1.0, -1.0};
  /// The distance reward's travel distance to views beyond the local grid runs along a roadmap
  /// of where the team has flown (planning::TravelGraph: the robot's trail and teammates'
  /// sensor origins), not in a straight line from the grid's faces (the paper's rule, false).
  bool roadmap_distance = true;
  planning::TravelGraph::Config roadmap;
  /// The shared map proposes, the robot's own recent depth frames dispose: a plan's first
  /// action must keep planner.evidence against what the robot itself saw (planning::OwnEvidence),
  /// and a robot without a new plan brakes rather than fly on into actions that were not.
  bool confirm_with_own_evidence = true;
  planning::OwnEvidence::Config own_evidence;

  template <class V>
  void visitFields(V& v) {
    v("enabled", enabled);
    v("planner", planner);
    v("start_free_radius_m", start_free_radius_m);
    v("trail_free_radius_m", trail_free_radius_m);
    v("trail_length", trail_length);
    v("plan_ahead_s", plan_ahead_s);
    v("settle_unresolved", settle_unresolved);
    v("escape_collision_radius_m", escape_collision_radius_m);
    v("escape_never_closer", escape_never_closer);
    v("bumper", bumper);
    v("give_up_after_s", give_up_after_s);
    v("retreat_m", retreat_m);
    v("retreat_duration_s", retreat_duration_s);
    v("give_up_after_hits", give_up_after_hits);
    v("stall_after_s", stall_after_s);
    v("stall_radius_m", stall_radius_m);
    v("stall_yaw_rad", stall_yaw_rad);
    v("geofence_min_m", geofence_min_m);
    v("geofence_max_m", geofence_max_m);
    v("roadmap_distance", roadmap_distance);
    v("roadmap", roadmap);
    v("confirm_with_own_evidence", confirm_with_own_evidence);
    v("own_evidence", own_evidence);
  }
  /// True when a geofence is set.
  bool hasGeofence() const { return (geofence_min_m.array() <= geofence_max_m.array()).all(); }
  void validate(config::Issues& issues) const {
    issues.check(start_free_radius_m >= 0.0, "start_free_radius_m", "must be >= 0");
    issues.check(trail_free_radius_m >= 0.0, "trail_free_radius_m", "must be >= 0");
    issues.check(trail_length >= 0, "trail_length", "must be >= 0");
    issues.check(plan_ahead_s >= 0.0, "plan_ahead_s", "must be >= 0");
    issues.nested("bumper", bumper);
    issues.nested("roadmap", roadmap);
    issues.nested("own_evidence", own_evidence);
    issues.check(give_up_after_s >= 0.0, "give_up_after_s", "must be >= 0");
    issues.check(retreat_m >= 0.0, "retreat_m", "must be >= 0");
    issues.check(retreat_duration_s > 0.0, "retreat_duration_s", "must be > 0");
    issues.check(give_up_after_hits >= 0, "give_up_after_hits", "must be >= 0 (0: never)");
    issues.check(stall_after_s >= 0.0, "stall_after_s", "must be >= 0 (0: off)");
    issues.check(stall_radius_m > 0.0, "stall_radius_m", "must be > 0");
    issues.check(stall_yaw_rad > 0.0, "stall_yaw_rad", "must be > 0");
    issues.check(escape_collision_radius_m >= 0.0 && escape_collision_radius_m < planner.safe_set.collision_radius_m,
                 "escape_collision_radius_m", "must be in [0, planner.safe_set.collision_radius_m)");
    const bool off = (geofence_min_m.array() > geofence_max_m.array()).all();
    issues.check(hasGeofence() || off, "geofence_max_m", "must be >= geofence_min_m on every axis (or min > max on all: no fence)");
  }
};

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
  bool brake = false;    ///< `command` is a stop: no safe plan, and the plan being flown led closer to an obstacle
  bool escape = false;   ///< `command` is a plan of the escape search (nothing was safe at the planner's radius)
  bool pinned = false;   ///< stopped give_up_after_hits times at this spot: stuck, and no command
  /// The search this outcome comes from had to leave the stall ball (PlanningSection::stall_after_s).
  std::optional<planning::LeaveRegion> left = std::nullopt;
};

/// One robot's planner side (Sec. V): turns the local grid into the planner's snapshot (the
/// robot's own volume and trail known free), keeps the view library, replans on the
/// receding horizon and keeps the last safe plan when planning fails. Simulated time is passed
/// in; with plan_ahead_s > 0 the search runs on a worker thread between two calls.
class PlanningNode {
 public:
  PlanningNode(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid, std::uint16_t robot,
               std::uint16_t incarnation, std::uint64_t seed);
  /// Waits for a replan still running on the worker.
  ~PlanningNode();
  PlanningNode(const PlanningNode&) = delete;
  PlanningNode& operator=(const PlanningNode&) = delete;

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
  bool settled(const Eigen::Vector3i& cell) const;
  /// Merges a teammate's view delta (held while a search runs, merged when it ends).
  void mergeViews(const planning::ViewLibraryDelta& delta);
  /// A place a teammate's body has been (a sensor origin of its map), for the roadmap: trail
  /// `trail` (robot and incarnation), `order` increasing along it.
  struct TeamPlace {
    std::uint32_t trail = 0;
    std::uint64_t order = 0;
    Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  };
  /// Adds teammates' places to the roadmap (held while a search runs).
  void addTeamPlaces(std::span<const TeamPlace> places);
  /// Takes one of the robot's own depth frames (at now_s, the body at body_W) into its own
  /// evidence (held while a search runs).
  void observe(const sensor::DepthImage& frame, const Eigen::Vector3d& body_W, double now_s);
  /// The roadmap (only while no search runs).
  const planning::TravelGraph& roadmap() const { return graph_; }

  /// What the robot ran into so far.
  const planning::ContactMap& contacts() const { return contacts_; }
  /// Live views of the library (as of the last finished replan).
  std::size_t views() const { return views_; }
  const std::optional<motion::PolyTrajectory>& currentPlan() const { return plan_; }
  /// The planner's view of the last replan's grid (known free carved, fence applied); only
  /// while no search runs.
  const planning::GridSnapshot& snapshot() const { return snapshot_; }
  /// The view library; only while no search runs.
  const planning::ViewLibrary& library() const { return library_; }

 private:
  /// A search's result and the safe set it was decided on (the escape planner's when that
  /// search ran: every search had no safe plan).
  struct Searched {
    planning::PlanResult result;
    const planning::SafeSet* safe = nullptr;  ///< nullptr: no search ran
    bool escape = false;                      ///< `result` is the escape search's
  };
  /// The search started ahead of time: its start time and its result.
  struct Pending {
    double start_s = 0.0;
    std::future<Searched> result;
    std::optional<planning::LeaveRegion> leave;  ///< the ball its search had to leave
  };

  /// The plan's state at now_s while the body flies it: within kStalePlanM of it and not found
  /// stopped short of it at this replan.
  std::optional<motion::FlatState> onPlan(double now_s) const;
  motion::FlatState startState(const Eigen::Vector3d& position_W, double yaw_rad, double now_s) const;
  /// Snapshot of the grid as the planner sees it, into snapshot_.
  void prepareSnapshot(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W);
  /// The planner's search from `start` at t_s, with the escape radius when nothing is safe.
  Searched search(const motion::FlatState& start, double t_s, std::uint64_t seed,
                  const std::optional<planning::LeaveRegion>& leave);
  /// Follows where the robot has stood still (while it had plans to fly) and sets leave_ once
  /// it has stood within stall_radius_m, facing within stall_yaw_rad, for stall_after_s.
  void watchStall(const Eigen::Vector3d& position_W, double yaw_rad, double now_s);
  /// Removes the library's views the robot took since the last call (along the plan it flew
  /// and at its true pose now).
  planning::ViewLibraryDelta consumeVisitedViews(const Eigen::Vector3d& position_W, double yaw_rad, double now_s);
  /// Adopts a finished search's plan (or keeps the last one) and returns what it decided.
  ReplanOutcome finish(Searched searched, double now_s, const std::optional<planning::LeaveRegion>& left);
  /// True when the rest of the plan being flown, from now_s, comes closer than `safe`'s
  /// collision radius to an obstacle or unknown cell of its grid, and a cell closer than the
  /// robot is now (or leaves the grid).
  bool planLeadsCloser(const planning::SafeSet& safe, double now_s) const;
  /// Where to fly when nothing ahead is safe: straight back off a contact the robot is still
  /// at, else back along its trail; nullopt if neither is free.
  std::optional<Eigen::Vector3d> retreatTarget() const;
  void carveKnownFree(planning::GridSnapshot& snapshot) const;
  void fenceOutside(planning::GridSnapshot& snapshot) const;
  /// Marks the cells the robot's own view at `pose` leaves uncertain as unresolvable.
  void settleUnresolved(const planning::ViewPose& pose);
  static void carveSphere(planning::GridSnapshot& snapshot, const Eigen::Vector3d& center_W, double radius_m);

  PlanningSection config_;
  planning::GridSnapshotBuilder builder_;
  planning::ExplorationPlanner planner_;
  planning::ExplorationPlanner escape_planner_;  ///< the same with escape_collision_radius_m
  planning::ViewLibrary library_;
  planning::GridSnapshot snapshot_;
  std::optional<motion::PolyTrajectory> plan_;
  double replan_at_s_ = -1.0;
  double last_plan_s_ = -1.0;  ///< when the last new plan was found (or the first replan)
  Eigen::Vector3d position_W_ = Eigen::Vector3d::Zero();  ///< true pose at the last replan
  double yaw_rad_ = 0.0;
  bool stopped_ = false;  ///< the last replan found the body stopped short of plan_ (the bumper)
  std::vector<Eigen::Vector3d> retreat_starts_W_;  ///< where retreats started since the last plan
  std::optional<Eigen::Vector3d> pinned_W_;        ///< where the robot was stopped give_up_after_hits times
  Eigen::Vector3d still_W_ = Eigen::Vector3d::Zero();  ///< where the robot has stood since still_since_s_
  double still_yaw_rad_ = 0.0;                     ///< and the way it has faced
  double still_since_s_ = -1.0;                    ///< < 0: not watching (no plan yet, or done)
  std::optional<planning::LeaveRegion> leave_;     ///< the search must leave this ball (stalled)
  std::deque<Eigen::Vector3d> trail_W_;
  std::optional<Eigen::Vector3d> start_W_;
  std::uint64_t seed_;
  std::uint64_t replans_ = 0;
  std::size_t views_ = 0;
  double visits_checked_s_ = -1.0;  ///< consumeVisitedViews covered the flight up to here
  std::optional<Pending> pending_;
  std::vector<planning::ViewLibraryDelta> held_views_;
  planning::TravelGraph graph_;            ///< the worker's while a search runs
  std::vector<TeamPlace> held_places_;     ///< teammates' places that came during a search
  planning::OwnEvidence evidence_;         ///< the worker's while a search runs
  /// An own frame that came during a search: its pixels, image and body position, time.
  struct HeldFrame {
    std::vector<std::uint16_t> depth_mm;
    sensor::DepthImage image;
    Eigen::Vector3d body_W;
    double now_s = 0.0;
  };
  std::vector<HeldFrame> held_frames_;
  std::uint64_t trail_places_ = 0;         ///< own trail places added to graph_
  planning::ContactMap contacts_;                ///< what the robot ran into
  std::unordered_set<std::int64_t> unresolved_;  ///< cells (packed world indices) settled as occupied
  std::vector<Eigen::Vector3d> outside_frontiers_W_;  ///< of the search in progress (the worker's while pending)
  std::vector<std::int64_t> scratch_cells_;  ///< teammates' deltas that came during a search
};

}  // namespace murmur::robot_agent

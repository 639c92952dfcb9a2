#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include "common/motion/poly_trajectory.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/grid_snapshot_builder.h"
#include "robot_agent/planning/view_library.h"

namespace murmur::robot_agent {

/// The `planning` section: the planner plus when to replan.
struct PlanningSection {
  bool enabled = true;                    ///< plan and fly (false: hover and only map)
  planning::ExplorationPlanner::Config planner;
  double start_free_radius_m = 0.75;      ///< the launch site is clear (world_sim starts robots 0.8 m from anything): free around the first position
  double trail_free_radius_m = 0.3;       ///< the robot's body (0.3 m sphere) swept along its trail is free space
  int trail_length = 600;                 ///< past positions kept free in the planner's view
  double replan_margin_s = 0.0;           ///< replan this long before the first action ends
  /// The region to explore (frame W): cells outside count as obstacles, so robots neither fly
  /// out of an open-topped building nor value what lies beyond. Off when min > max.
  Eigen::Vector3d geofence_min_m{1.0, 1.0, 1.0};
  Eigen::Vector3d geofence_max_m{-1.0, -1.0, -1.0};

  template <class V>
  void visitFields(V& v) {
    v("enabled", enabled);
    v("planner", planner);
    v("start_free_radius_m", start_free_radius_m);
    v("trail_free_radius_m", trail_free_radius_m);
    v("trail_length", trail_length);
    v("replan_margin_s", replan_margin_s);
    v("geofence_min_m", geofence_min_m);
    v("geofence_max_m", geofence_max_m);
  }
  /// True when a geofence is set.
  bool hasGeofence() const { return (geofence_min_m.array() <= geofence_max_m.array()).all(); }
  void validate(config::Issues& issues) const {
    issues.check(start_free_radius_m >= 0.0, "start_free_radius_m", "must be >= 0");
    issues.check(trail_free_radius_m >= 0.0, "trail_free_radius_m", "must be >= 0");
    issues.check(trail_length >= 0, "trail_length", "must be >= 0");
    issues.check(replan_margin_s >= 0.0, "replan_margin_s", "must be >= 0");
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
};

/// One robot's planner side (Sec. V): turns the local grid into the planner's snapshot (the
/// robot's own volume and trail known free), keeps the view library, replans on the
/// receding horizon and keeps the last safe plan when planning fails. Pure: time passed in.
class PlanningNode {
 public:
  PlanningNode(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid, std::uint16_t robot,
               std::uint16_t incarnation, std::uint64_t seed);

  /// True when the current plan's first action is (almost) done, or there is no plan.
  bool dueAt(double now_s) const;
  /// Replans from the robot's state at now_s (true position; velocity from the last plan).
  ReplanOutcome replan(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W, double yaw_rad, double now_s);
  /// Merges a teammate's view delta.
  int mergeViews(const planning::ViewLibraryDelta& delta) { return library_.merge(delta); }

  std::size_t views() const { return library_.size(); }
  const std::optional<motion::PolyTrajectory>& currentPlan() const { return plan_; }

 private:
  motion::FlatState startState(const Eigen::Vector3d& position_W, double yaw_rad, double now_s) const;
  void carveKnownFree(planning::GridSnapshot& snapshot) const;
  void fenceOutside(planning::GridSnapshot& snapshot) const;
  static void carveSphere(planning::GridSnapshot& snapshot, const Eigen::Vector3d& center_W, double radius_m);

  PlanningSection config_;
  planning::GridSnapshotBuilder builder_;
  planning::ExplorationPlanner planner_;
  planning::ViewLibrary library_;
  planning::GridSnapshot snapshot_;
  std::optional<motion::PolyTrajectory> plan_;
  double replan_at_s_ = -1.0;
  std::deque<Eigen::Vector3d> trail_W_;
  std::optional<Eigen::Vector3d> start_W_;
  std::uint64_t seed_;
  std::uint64_t replans_ = 0;
};

}  // namespace murmur::robot_agent

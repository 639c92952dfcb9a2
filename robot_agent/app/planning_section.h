#pragma once

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/planning/contact_map.h"
#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/own_evidence.h"
#include "robot_agent/planning/plan_supervisor.h"
#include "robot_agent/planning/travel_graph.h"

namespace murmur::robot_agent {

/// The `planning` section: the planner plus when to replan.
struct PlanningSection {
  bool enabled = true;                    ///< plan and fly (false: hover and only map)
  planning::ExplorationPlanner::Config planner;  ///< the search: primitives, rewards, safe set, MCTS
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
  double retreat_duration_s = 3.0;  ///< how long the retreat (or the back-off) takes
  /// When no straight retreat is free either: retrace the robot's own trail, through the volume
  /// its body swept, for up to this many metres of path (doubled for every earlier retrace that
  /// started within stall_radius_m of here, up to 8 times), at the retreat's peak speed, then
  /// plan again (planning::trailRetracePath). A robot that flew into a shaft or a dead end whose
  /// shared map holds no safe way out flies back the way it came instead of giving up. 0: off.
  double retrace_m = 4.0;
  /// A robot stopped this many times at one spot (any way; bumper.stale_m) cannot get free
  /// without hitting something again: it stops commanding motion and reports that it cannot
  /// move on (ReplanOutcome::pinned). 0: never.
  int give_up_after_hits = 3;
  /// Stall watchdog: a robot whose plans have kept it within stall_radius_m of one point for
  /// stall_after_s simulated s without turning to a way it has not faced there (more than
  /// stall_yaw_rad from every way faced) while it still had something to explore (a hover or a
  /// turn back and forth chosen again and again) must leave: its searches allow no action that
  /// starts and ends inside that ball (planning::LeaveRegion) until it has left. If nothing can
  /// leave, the replan has no safe plan (retreat, then give_up_after_s). Turning in place to
  /// look somewhere new is not a stall. 0: off.
  double stall_after_s = 10.0;
  double stall_radius_m = 0.25;  ///< the stall watchdog's ball
  double stall_yaw_rad = 0.3;    ///< a way faced counts as new beyond this from every way faced in the ball
  /// Min corner of the box the robots may fly in (frame W); cells outside count as obstacles.
  /// min > max on every axis (the default): the launcher sets the world's bounds.
  Eigen::Vector3d geofence_min_m{1.0, 1.0, 1.0};
  Eigen::Vector3d geofence_max_m{-1.0, -1.0, -1.0};  ///< max corner of the geofence
  /// The distance reward's travel distance to views beyond the local grid runs along a roadmap
  /// of where the team has flown (planning::TravelGraph: the robot's trail and teammates'
  /// sensor origins), not in a straight line from the grid's faces (the paper's rule, false).
  bool roadmap_distance = true;
  planning::TravelGraph::Config roadmap;  ///< the roadmap's spacing and reach
  /// The shared map proposes, the robot's own recent depth frames dispose: a plan's first
  /// action must keep planner.evidence against what the robot itself saw (planning::OwnEvidence),
  /// and a robot without a new plan brakes rather than fly on into actions that were not.
  bool confirm_with_own_evidence = true;
  planning::OwnEvidence::Config own_evidence;  ///< the robot's own recent frames that confirm a plan's first action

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
    v("retrace_m", retrace_m);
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
    issues.check(retrace_m >= 0.0, "retrace_m", "must be >= 0 (0 = off)");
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

/// The supervisor's rules of a planning section.
planning::PlanSupervisor::Config supervisorConfig(const PlanningSection& section);

}  // namespace murmur::robot_agent

#pragma once

#include <optional>
#include <span>
#include <vector>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"
#include "robot_agent/planning/distance_field.h"
#include "robot_agent/planning/grid_snapshot.h"
#include "robot_agent/planning/guided_motion.h"
#include "robot_agent/planning/information_reward.h"
#include "robot_agent/planning/motion_primitives.h"
#include "robot_agent/planning/own_evidence.h"
#include "robot_agent/planning/safe_set.h"

namespace murmur::planning {

/// A ball the plan must leave: an action that starts inside it must end outside it (the stall
/// watchdog's constraint for a robot whose plans kept it in one place; PlanningNode).
struct LeaveRegion {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  /// True when p_W lies inside the ball.
  bool contains(const Eigen::Vector3d& p_W) const { return (p_W - centre_W).norm() <= radius_m; }
};

/// The robot's own evidence that a plan's first action (the one flown before the next
/// replan) must keep (confirms()).
struct FirstActionEvidence {
  const OwnEvidence* evidence = nullptr;
  EvidenceRule rule;
  double now_s = 0.0;
  double brake_mps2 = 2.0;
  Eigen::Vector3d root_W = Eigen::Vector3d::Zero();  ///< where the first action starts (the plan's x_0)
};

/// What a plan's actions must do besides keeping the safe set's collision radius.
struct PlanConstraints {
  std::optional<LeaveRegion> leave;  ///< an action that starts inside this ball must end outside it
  double min_clearance_m = 0.0;      ///< every sample keeps at least this clearance (counts above the radius)
  std::optional<FirstActionEvidence> first_action;  ///< the first action also keeps the robot's own evidence
};

/// Problem (2) of the paper for Mcts: states are flat states, actions the motion primitives
/// (the last one ends at rest), an action is allowed only if its segment is safe, and a full
/// sequence scores R_inf(views at x_1..x_T) + alpha R_dist. R_dist is the paper's R_dist(x_T)
/// plus early_progress times the mean of R_dist(x_t) over t = 1..T: among sequences that end
/// equally close, the one that closes in sooner wins. Without it a hover first and the same
/// moves after it score the same, the robot executes only the first action (the hover) and
/// replans the same tie: in the large warehouse a robot hovered for 590 s that way, its plans
/// promising 0.8 m of progress each time. Borrows its parts, which must
/// outlive it; not thread-safe (the information reward keeps scratch buffers). Make one per
/// replan: it memoises view gains of sequence prefixes, valid while the grid is unchanged.
class ExplorationProblem {
 public:
  using State = motion::FlatState;

  struct Config {
    double alpha = 15.0;            ///< weight of R_dist (nats per metre); 0 disables it (experiment E3)
    int view_cache_entries = 1024;  ///< sequence prefixes memoised per problem (~20 kB each)
    double early_progress = 0.1;    ///< weight of the mean progress along the sequence in R_dist (0: the paper's R_dist(x_T))

    template <class V>
    void visitFields(V& v) {
      v("alpha", alpha);
      v("view_cache_entries", view_cache_entries);
      v("early_progress", early_progress);
    }
    void validate(config::Issues& issues) const;
  };

  /// `distance` may be null (no distance reward); `guided` may be null (primitives only). The
  /// guided actions follow the distance field, so they exist only with both.
  ExplorationProblem(Config config, const GridSnapshot& grid, const MotionPrimitiveLibrary& primitives,
                     const SafeSet& safe, InformationReward& information, const DistanceField* distance,
                     PlanConstraints constraints = {}, const GuidedMotion* guided = nullptr);

  /// Number of actions: the primitives, then the guided actions (with a distance field).
  int numActions() const { return primitives_.size() + guidedActions(); }
  /// End state of action `a` from `s`, std::nullopt if infeasible, unsafe (closer than the
  /// larger of the collision radius and min_clearance_m), starting and ending inside the
  /// LeaveRegion, or, from the plan's start, not confirmed by the robot's own evidence.
  std::optional<State> step(const State& s, int a, bool last) const;
  /// The segment of action `a` from `s` (feasible, not checked against the safe set).
  std::optional<motion::PolySegment> segment(const State& s, int a, bool last) const;
  /// R_inf + alpha R_dist of the sequence x_0 .. x_T (x_0 itself takes no view).
  double reward(std::span<const State> path);
  /// R_dist of the sequence x_0 .. x_T in metres (before alpha); 0 without a distance field.
  double distanceGain(std::span<const State> path) const;
  /// The segments of `actions` from `start` (all feasible), the last one ending at rest.
  /// std::nullopt if some primitive is infeasible.
  std::optional<motion::PolyTrajectory> trajectory(double start_time_s, const State& start,
                                                   std::span<const int> actions) const;

 private:
  int guidedActions() const { return guided_ && distance_ ? guided_->size() : 0; }

  Config config_;
  const GridSnapshot& grid_;
  const MotionPrimitiveLibrary& primitives_;
  const GuidedMotion* guided_;
  const SafeSet& safe_;
  InformationReward& information_;
  const DistanceField* distance_;
  std::optional<LeaveRegion> leave_;
  std::optional<FirstActionEvidence> first_action_;
  double clearance_m_;  // the larger of the safe set's collision radius and min_clearance_m
  std::vector<ViewPose> views_;
  ViewPrefixCache cache_;
};

}  // namespace murmur::planning

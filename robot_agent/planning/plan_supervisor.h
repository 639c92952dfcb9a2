#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/exploration_problem.h"

namespace murmur::planning {

/// What a robot's planning is doing, as its supervisor decided at the last replan.
enum class SupervisorState {
  kExploring,   ///< flying plans of the search
  kStalled,     ///< its plans kept it in one place: its searches must leave there
  kEscaping,    ///< flying a plan of the escape search (nothing was safe at the planner's radius)
  kRetreating,  ///< flying back along its trail (nothing ahead was safe, and it was not flying)
  kBraking,     ///< stopping: no new plan while flying
  kGivingUp,    ///< no plan for give_up_after_s, or stopped again and again at one spot: reports done
  kDone,        ///< nothing left worth exploring within reach
};

/// YAML/log spellings of SupervisorState.
constexpr std::array<std::pair<SupervisorState, const char*>, 7> enumNames(SupervisorState) {
  return {{{SupervisorState::kExploring, "exploring"},
           {SupervisorState::kStalled, "stalled"},
           {SupervisorState::kEscaping, "escaping"},
           {SupervisorState::kRetreating, "retreating"},
           {SupervisorState::kBraking, "braking"},
           {SupervisorState::kGivingUp, "giving_up"},
           {SupervisorState::kDone, "done"}}};
}
const char* toString(SupervisorState state);

/// What one finished search found, and the situation it was decided in.
struct ReplanInput {
  double now_s = 0.0;
  PlannerStatus status = PlannerStatus::kNoPlanInBudget;
  bool has_plan = false;          ///< a trajectory came with kPlanned
  bool escape = false;            ///< that plan is the escape search's
  bool flying = false;            ///< the body is on its current plan, which has not ended
  bool pinned = false;            ///< stopped give_up_after_hits times at this spot
  bool retreat_available = false;  ///< a retreat target exists (trail or straight off a contact)
  bool plan_leads_closer = false;  ///< the rest of the plan being flown comes closer to what the map holds
};

/// What the robot does next.
enum class ReplanAction {
  kAdopt,    ///< fly the search's plan
  kRetreat,  ///< fly back to the retreat target
  kBrake,    ///< stop along the current plan's velocity
  kKeep,     ///< go on with the current plan (it ends at rest), try again soon
  kHold,     ///< command nothing more
};

/// The supervisor's decision.
struct ReplanDecision {
  ReplanAction action = ReplanAction::kKeep;
  SupervisorState state = SupervisorState::kExploring;
  double retry_s = 0.0;  ///< with kKeep, kBrake and kHold: the next replan this much later
  bool stuck = false;    ///< report that it cannot move on (done for the team's run)
  bool pinned = false;   ///< stuck because something stops it here again and again
};

/// The rules around the planner's searches (docs/planning.md, "What makes a robot actually
/// explore"): the stall watchdog (a robot whose plans keep it within stall_radius_m for
/// stall_after_s without facing a way it has not faced there must leave), retreat when nothing ahead is safe and
/// it is not flying, braking when a search fails while it flies, giving up after give_up_after_s
/// without a plan, done when nothing is left to gain. A pure state machine: time is passed in,
/// decisions come out; no planner, grid or clock inside. Not thread-safe.
class PlanSupervisor {
 public:
  struct Config {
    double give_up_after_s = 30.0;  ///< without a new plan this long: stuck (0: never)
    double stall_after_s = 10.0;    ///< standing still this long while exploring: must leave (0: off)
    double stall_radius_m = 0.25;
    double stall_yaw_rad = 0.3;     ///< a way faced counts as new beyond this from every other
    /// The plan's first action was confirmed by the robot's own evidence, the rest was not: a
    /// failed search while flying brakes. false: it brakes only when the plan leads closer.
    bool brake_on_failure = true;
    double retry_s = 0.5;        ///< after a replan without a new plan
    double done_recheck_s = 2.0;  ///< once done, stuck or pinned
  };

  explicit PlanSupervisor(Config config) : config_(config) {}

  const Config& config() const { return config_; }
  /// Follows where the robot has stood (true pose at a replan). Returns the ball its searches
  /// must leave, once it has stood within stall_radius_m for stall_after_s without turning to a
  /// new way (more than stall_yaw_rad from every way faced there); moving out of the ball starts
  /// the watch again, turning to a new way restarts its clock. Turning back and forth between
  /// ways already faced is a stall.
  std::optional<LeaveRegion> watch(const Eigen::Vector3d& position_W, double yaw_rad, double now_s);
  /// The ball the next search must leave, if any.
  const std::optional<LeaveRegion>& leave() const { return leave_; }
  /// Decides on a finished search.
  ReplanDecision decide(const ReplanInput& in);
  /// The state of the last decision.
  SupervisorState state() const { return state_; }

 private:
  Config config_;
  SupervisorState state_ = SupervisorState::kExploring;
  double last_plan_s_ = -1.0;  ///< when the last new plan was found (or the first decision)
  Eigen::Vector3d still_W_ = Eigen::Vector3d::Zero();
  /// The ways faced while within the ball, each more than stall_yaw_rad from the others (at
  /// most 2 pi / stall_yaw_rad of them).
  std::vector<double> faced_yaws_rad_;
  double still_since_s_ = -1.0;  ///< < 0: not watching (no decision yet, or done)
  std::optional<LeaveRegion> leave_;
};

}  // namespace murmur::planning

#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stop_token>
#include <utility>
#include <vector>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"
#include "robot_agent/planning/distance_field.h"
#include "robot_agent/planning/exploration_problem.h"
#include "robot_agent/planning/grid_snapshot.h"
#include "robot_agent/planning/information_reward.h"
#include "robot_agent/planning/mcts.h"
#include "robot_agent/planning/motion_primitives.h"
#include "robot_agent/planning/safe_set.h"
#include "robot_agent/planning/travel_graph.h"
#include "robot_agent/planning/view_library.h"

namespace murmur::planning {

/// Sources of the distance reward R_dist (experiments E1/E2, E4, E3 of docs/experiments.md).
enum class DistanceSource {
  kViewLibrary,  ///< views of the library (Sec. V-C)
  kFrontiers,    ///< frontier cells of the local grid (baseline)
  kNone,         ///< no distance reward (alpha = 0)
};

/// YAML spellings of DistanceSource.
constexpr std::array<std::pair<DistanceSource, const char*>, 3> enumNames(DistanceSource) {
  return {{{DistanceSource::kViewLibrary, "view_library"},
           {DistanceSource::kFrontiers, "frontiers"},
           {DistanceSource::kNone, "none"}}};
}

/// Outcome of one replan.
enum class PlannerStatus {
  kPlanned,         ///< a safe plan with something to gain
  kNothingToGain,   ///< a safe plan, but no local information and no distance target remain (done)
  kNoSafePlan,      ///< no safe sequence exists from the start: keep the previous plan
  kNoPlanInBudget,  ///< the budget ended before a safe plan was found: keep the previous plan
};

/// YAML/log spelling of a PlannerStatus.
const char* toString(PlannerStatus status);

/// Inputs of one replan besides the local grid and the view library (ExplorationPlanner::plan).
struct PlanRequest {
  motion::FlatState start;  ///< x_0
  double now_s = 0.0;       ///< simulated time at x_0: the plan's start and the library's stamp
  std::uint64_t seed = 0;   ///< seeds MCTS and Algorithm 1: the same request plans the same
  /// DistanceSource::kFrontiers only: frontiers of the team's map (cluster centroids of the
  /// global grid, E4). Those outside the grid's box, the boundary_views nearest, set the
  /// boundary values as outside views do.
  std::span<const Eigen::Vector3d> outside_frontiers_W;
  /// With it, every action that starts inside this ball must end outside it (kNoSafePlan if
  /// none can): the stall watchdog's constraint.
  std::optional<LeaveRegion> must_leave;
  /// The robot's own recent depth evidence, which the plan's first action must keep
  /// (Config::evidence); nullptr: the shared map alone decides.
  const OwnEvidence* evidence = nullptr;
  /// DistanceSource::kViewLibrary: the roadmap that carries the travel distance to views
  /// beyond the grid (nodes inside the grid seed the field at their travel distance); the
  /// plan links the start and verifies views on it. nullptr: the paper's boundary values
  /// (straight-line distance to the nearest outside view).
  TravelGraph* graph = nullptr;
  /// Asked to stop (the search's result is no longer wanted): MCTS ends after its current
  /// iteration and the result is kNoPlanInBudget unless a plan was found. Default: never.
  std::stop_token stop = {};
};

/// Result of ExplorationPlanner::plan.
struct PlanResult {
  PlannerStatus status = PlannerStatus::kNoPlanInBudget;
  motion::PolyTrajectory trajectory;  ///< whole plan from now_s, ends at rest (empty without a plan)
  double execute_until_s = 0.0;       ///< end of the first action: replan then (receding horizon)
  std::vector<int> actions;           ///< primitive indices of the plan
  std::vector<motion::FlatState> states;  ///< x_0 .. x_T
  double reward = 0.0;                ///< R_inf + alpha R_dist
  double information_nats = 0.0;      ///< R_inf of the plan's views
  double distance_gain_m = 0.0;       ///< R_dist of the plan (before alpha): ExplorationProblem::distanceGain
  std::int64_t iterations = 0;        ///< MCTS iterations used
  ViewLibraryDelta view_delta;        ///< library changes of this replan, to publish
  ViewLibrary::UpdateStats view_stats;  ///< Algorithm 1 counters (kViewLibrary only)
  DistanceField::Stats distance_stats;  ///< sources and marched cells
  std::int64_t frontier_cells = 0;    ///< frontier sources in the grid (kFrontiers only; outside ones: distance_stats.outside_views)
};

/// The planner of Sec. V for one robot: per replan, the safe set, Algorithm 1 on the view
/// library, the distance field, and MCTS over motion primitives for R_inf + alpha R_dist.
/// Owns its parts and reuses their buffers; not thread-safe.
class ExplorationPlanner {
 public:
  struct Config {
    MotionPrimitiveLibrary::Config primitives;  ///< actions and limits
    GuidedMotion::Config guided;                ///< actions down the distance field, beside the primitives
    EvidenceRule evidence;                      ///< what the first action keeps of the robot's own evidence
    SafeSet::Config safe_set;                   ///< collision radius, obstacle threshold
    InformationReward::Config information = defaultInformation();  ///< camera beams, CSQMI, known thresholds
    DistanceField::Config distance;             ///< boundary distance scale
    Mcts::Config mcts;                  ///< horizon, iterations, UCT constant
    ExplorationProblem::Config problem; ///< alpha (nats per metre), view memo size
    ViewLibrary::Config view_library;   ///< Algorithm 1 parameters
    DistanceSource distance_source = DistanceSource::kViewLibrary;  ///< E1/E2 views, E4 frontiers, E3 none
    int boundary_views = 16;            ///< nearest outside views that set the boundary values
    double frontier_unknown_band = 0.01;  ///< |p - 0.5| <= this is unknown for frontier detection
    double nothing_to_gain_nats = 3.0;  ///< with no reachable target, plans gaining less than this (eps_view) end exploring
    /// Above safe_set.collision_radius_m: the plan's actions keep at least the clearance the
    /// start has, up to this, so a plan never leads closer to what the map holds than the
    /// robot already is (the escape planner, whose radius is below the safe one). 0: off.
    double never_closer_up_to_m = 0.0;
    /// The distance fields' domain holds the free cells within this of the plan's start besides
    /// the safe set (the body's own sphere): a robot nearer a surface than the collision radius
    /// still has distances to its views (and is not done while it has some).
    double start_traversable_m = 0.3;
    /// With the roadmap: a view's distance source starts this far times (1 - gain /
    /// full_view_gain_nats) out, so that a view worth little (the last cells of a shaft's top
    /// a forward camera never sees) does not outweigh a rich one a little farther. 0: every
    /// view counts the same (the paper's).
    double small_view_penalty_m = 0.0;
    double full_view_gain_nats = 30.0;  ///< views worth this much or more count at their distance

    template <class V>
    void visitFields(V& v) {
      v("primitives", primitives);
      v("guided", guided);
      v("evidence", evidence);
      v("safe_set", safe_set);
      v("information", information);
      v("distance", distance);
      v("mcts", mcts);
      v("problem", problem);
      v("view_library", view_library);
      v("distance_source", distance_source);
      v("boundary_views", boundary_views);
      v("frontier_unknown_band", frontier_unknown_band);
      v("nothing_to_gain_nats", nothing_to_gain_nats);
      v("never_closer_up_to_m", never_closer_up_to_m);
      v("start_traversable_m", start_traversable_m);
      v("small_view_penalty_m", small_view_penalty_m);
      v("full_view_gain_nats", full_view_gain_nats);
    }
    /// Reports out-of-range values, nested keys prefixed.
    void validate(config::Issues& issues) const;
    /// The information reward with known thresholds at the default mapping grid's clamps
    /// (p 0.1192 and 0.9707, widened by 1e-4), so explored cells carry no information.
    static InformationReward::Config defaultInformation();
  };

  /// A planner with a valid Config.
  explicit ExplorationPlanner(Config config);

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// One replan on the local grid; updates `library` (Algorithm 1) and returns its delta in
  /// the result. Deterministic for a given request.
  PlanResult plan(const GridSnapshot& grid, ViewLibrary& library, const PlanRequest& request);

  /// Safe set of the last replan.
  const SafeSet& safeSet() const { return safe_; }
  /// Distance field of the last replan (all +infinity with DistanceSource::kNone).
  const DistanceField& distanceField() const { return distance_; }
  /// The information reward (its known rules and camera).
  const InformationReward& information() const { return information_; }
  /// The motion primitives.
  const MotionPrimitiveLibrary& primitives() const { return primitives_; }

 private:
  DistanceField::Stats computeViewDistances(const GridSnapshot& grid, const ViewLibrary& library);
  /// The distance added to a view's source for its gain (small_view_penalty_m).
  double smallViewPenaltyM(double gain_nats) const;
  /// The field from the views in the grid and the roadmap's nodes in it (views beyond the
  /// roadmap's reach set the boundary values as in computeViewDistances).
  DistanceField::Stats computeGraphDistances(const GridSnapshot& grid, const ViewLibrary& library, TravelGraph& graph,
                                             const Eigen::Vector3d& start_W);
  std::int64_t computeFrontierDistances(const GridSnapshot& grid, std::span<const Eigen::Vector3d> outside_frontiers_W,
                                        DistanceField::Stats& stats);

  Config config_;
  MotionPrimitiveLibrary primitives_;
  GuidedMotion guided_;
  SafeSet safe_;
  InformationReward information_;
  DistanceField distance_;
  DistanceField frontier_free_;  // first pass of the frontier baseline, over free cells
  std::vector<std::uint8_t> traversable_;  // the distance fields' domain of the last replan
  Mcts mcts_;
};

}  // namespace murmur::planning

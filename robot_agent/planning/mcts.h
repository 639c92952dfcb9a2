#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "common/config/config_issues.h"
#include "robot_agent/planning/termination_condition.h"

namespace murmur::planning {

/// What a planning call achieved.
enum class PlanStatus {
  kPlanned,         ///< a safe full-horizon plan was found
  kNoSafePlan,      ///< the whole tree was searched: no safe sequence reaches the horizon
  kNoPlanInBudget,  ///< the budget ended before any safe full-horizon sequence was found
};

/// YAML/log spelling of a PlanStatus.
const char* toString(PlanStatus status);

/// What Mcts needs from a problem. `step(x, a, last)` applies action a (the plan's last one if
/// `last`) and returns the next state, or std::nullopt if the action is unsafe or infeasible.
/// `reward(path)` scores a full sequence x_0 .. x_T at the end of the horizon.
template <class P>
concept MctsProblem = requires(P& p, const typename P::State& s, int a, bool last,
                               std::span<const typename P::State> path) {
  { p.numActions() } -> std::convertible_to<int>;
  { p.step(s, a, last) } -> std::same_as<std::optional<typename P::State>>;
  { p.reward(path) } -> std::convertible_to<double>;
};

/// Monte Carlo tree search with UCT over action sequences of a fixed horizon (Sec. V-B):
/// reward evaluated once per sampled full sequence, no discount, unsafe actions pruned,
/// random rollouts among safe actions. Seeded, no clocks. plan() is reentrant; the object
/// holds only its Config.
class Mcts {
 public:
  struct Config {
    int horizon = 3;                    ///< actions per plan
    double exploration_constant = 0.0;  ///< UCT constant; <= 0 selects 0.18 h^2 + 0.31
    int iterations = 0;                 ///< default budget; <= 0 selects 512/1024/2048/4000 by horizon
    bool normalize_rewards = true;      ///< divide mean rewards by the best reward seen so far

    template <class V>
    void visitFields(V& v) {
      v("horizon", horizon);
      v("exploration_constant", exploration_constant);
      v("iterations", iterations);
      v("normalize_rewards", normalize_rewards);
    }
    void validate(config::Issues& issues) const;
    /// The UCT constant in use (the default of docs/planning.md when not set).
    double explorationConstant() const;
    /// The default iteration budget in use (the default of docs/planning.md when not set).
    std::int64_t iterationBudget() const;
  };

  /// Counters of one plan() call.
  struct Stats {
    std::int64_t iterations = 0;
    std::int64_t nodes = 0;
    std::int64_t reward_evaluations = 0;
    std::int64_t failed_rollouts = 0;  ///< rollouts that met a state with no safe action
  };

  /// Outcome: the best sequence found (highest reward), its first action is the one to execute.
  template <class State>
  struct Result {
    PlanStatus status = PlanStatus::kNoPlanInBudget;
    std::vector<int> actions;    ///< horizon actions (empty unless kPlanned)
    std::vector<State> states;   ///< x_0 .. x_T (empty unless kPlanned)
    double reward = 0.0;
    Stats stats;
    /// First action of the plan, -1 if none.
    int firstAction() const { return actions.empty() ? -1 : actions.front(); }
  };

  /// A planner with a valid Config.
  explicit Mcts(Config config) : config_(config) {}
  /// The configuration in use.
  const Config& config() const { return config_; }

  /// Searches from `root` until `stop` says so. Deterministic for a given seed.
  template <MctsProblem P>
  Result<typename P::State> plan(P& problem, const typename P::State& root, const TerminationCondition& stop,
                                 std::uint64_t seed) const;

 private:
  Config config_;
};

}  // namespace murmur::planning

#include "robot_agent/planning/mcts_impl.h"

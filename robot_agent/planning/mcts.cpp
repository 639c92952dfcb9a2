#include "robot_agent/planning/mcts.h"

namespace murmur::planning {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kPlanned: return "planned";
    case PlanStatus::kNoSafePlan: return "no_safe_plan";
    case PlanStatus::kNoPlanInBudget: return "no_plan_in_budget";
  }
  return "unknown";
}

void Mcts::Config::validate(config::Issues& issues) const {
  issues.check(horizon >= 1 && horizon <= 16, "horizon", "must be in [1, 16]");
  issues.check(exploration_constant >= 0.0, "exploration_constant", "must be >= 0 (0 = default for the horizon)");
  issues.check(iterations >= 0, "iterations", "must be >= 0 (0 = default for the horizon)");
}

double Mcts::Config::explorationConstant() const {
  if (exploration_constant > 0.0) return exploration_constant;
  const double h = horizon;
  return 0.18 * h * h + 0.31;  // first author's public MCTS defaults (docs/planning.md)
}

std::int64_t Mcts::Config::iterationBudget() const {
  if (iterations > 0) return iterations;
  if (horizon <= 2) return 512;
  if (horizon <= 4) return 1024;
  if (horizon == 5) return 2048;
  return 4000;
}

}  // namespace murmur::planning

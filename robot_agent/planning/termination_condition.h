#pragma once

#include <cstdint>
#include <functional>
#include <utility>

namespace murmur::planning {

/// Budget of an anytime planner (OMPL's PlannerTerminationCondition): at most max_iterations,
/// and optionally a caller's predicate checked once per iteration (the caller may read a clock
/// there; the planner never does). Not thread-safe if the predicate is not.
class TerminationCondition {
 public:
  /// Stops after `max_iterations` iterations, or earlier once `stop_early()` returns true.
  explicit TerminationCondition(std::int64_t max_iterations, std::function<bool()> stop_early = {})
      : max_iterations_(max_iterations), stop_early_(std::move(stop_early)) {}

  /// True if the planner must stop after `iterations_done` iterations.
  bool shouldStop(std::int64_t iterations_done) const {
    return iterations_done >= max_iterations_ || (stop_early_ && stop_early_());
  }
  /// The iteration cap.
  std::int64_t maxIterations() const { return max_iterations_; }

 private:
  std::int64_t max_iterations_;
  std::function<bool()> stop_early_;
};

}  // namespace murmur::planning

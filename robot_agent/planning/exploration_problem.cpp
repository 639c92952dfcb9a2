#include "robot_agent/planning/exploration_problem.h"

#include <algorithm>

namespace murmur::planning {

void ExplorationProblem::Config::validate(config::Issues& issues) const {
  issues.check(alpha >= 0.0, "alpha", "must be >= 0");
  issues.check(view_cache_entries >= 0, "view_cache_entries", "must be >= 0");
  issues.check(early_progress >= 0.0, "early_progress", "must be >= 0 (0: the paper's R_dist(x_T))");
}

ExplorationProblem::ExplorationProblem(Config config, const GridSnapshot& grid, const MotionPrimitiveLibrary& primitives,
                                       const SafeSet& safe, InformationReward& information,
                                       const DistanceField* distance, PlanConstraints constraints,
                                       const GuidedMotion* guided)
    : config_(config),
      grid_(grid),
      primitives_(primitives),
      guided_(guided),
      safe_(safe),
      information_(information),
      distance_(distance),
      leave_(constraints.leave),
      first_action_(constraints.first_action),
      clearance_m_(std::max(safe.config().collision_radius_m, constraints.min_clearance_m)),
      cache_(static_cast<std::size_t>(config.view_cache_entries)) {}

std::optional<motion::PolySegment> ExplorationProblem::segment(const State& s, int a, bool last) const {
  const PrimitiveEnding ending = last ? PrimitiveEnding::kStop : PrimitiveEnding::kMoving;
  if (a < primitives_.size()) return primitives_.segment(s, a, ending);
  return guided_->segment(*distance_, s, a - primitives_.size(), ending);
}

std::optional<ExplorationProblem::State> ExplorationProblem::step(const State& s, int a, bool last) const {
  const std::optional<motion::PolySegment> seg = segment(s, a, last);
  if (!seg || !safe_.keeps(*seg, clearance_m_)) return std::nullopt;
  State end = seg->evaluate(seg->duration_s);
  if (leave_ && leave_->contains(s.position_m) && leave_->contains(end.position_m)) return std::nullopt;
  if (first_action_ && first_action_->evidence && s.position_m == first_action_->root_W &&
      !confirms(*first_action_->evidence, *seg, first_action_->rule, first_action_->now_s, first_action_->brake_mps2))
    return std::nullopt;
  return end;
}

double ExplorationProblem::reward(std::span<const State> path) {
  if (path.size() < 2) return 0.0;
  views_.clear();
  for (std::size_t t = 1; t < path.size(); ++t) views_.push_back({path[t].position_m, path[t].yaw_rad});
  double r = information_.sequence(grid_, views_, nullptr, &cache_);
  if (config_.alpha > 0.0) r += config_.alpha * distanceGain(path);
  return r;
}

double ExplorationProblem::distanceGain(std::span<const State> path) const {
  if (!distance_ || path.size() < 2) return 0.0;
  const double d0 = distance_->distance_m(path.front().position_m);  // looked up once per sequence
  double along = 0.0, last = 0.0;
  for (std::size_t t = 1; t < path.size(); ++t) along += last = distance_->progress(d0, path[t].position_m);
  const double mean = along / static_cast<double>(path.size() - 1);
  return last + config_.early_progress * mean;
}

std::optional<motion::PolyTrajectory> ExplorationProblem::trajectory(double start_time_s, const State& start,
                                                                     std::span<const int> actions) const {
  std::vector<motion::PolySegment> segments;
  State s = start;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const bool last = i + 1 == actions.size();
    const std::optional<motion::PolySegment> seg = segment(s, actions[i], last);
    if (!seg) return std::nullopt;
    segments.push_back(*seg);
    s = seg->evaluate(seg->duration_s);
  }
  return motion::PolyTrajectory(start_time_s, std::move(segments));
}

}  // namespace murmur::planning

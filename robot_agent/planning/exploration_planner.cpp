#include "robot_agent/planning/exploration_planner.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <random>

namespace murmur::planning {
namespace {

constexpr std::uint64_t kLibrarySeedSalt = 0x9E3779B97F4A7C15ULL;  // library RNG stream != MCTS's

PlannerStatus fromMcts(PlanStatus s) {
  switch (s) {
    case PlanStatus::kPlanned: return PlannerStatus::kPlanned;
    case PlanStatus::kNoSafePlan: return PlannerStatus::kNoSafePlan;
    case PlanStatus::kNoPlanInBudget: return PlannerStatus::kNoPlanInBudget;
  }
  return PlannerStatus::kNoPlanInBudget;
}

// The at most `n` of `points_W` outside the grid's box nearest to it (inside points dropped).
std::vector<Eigen::Vector3d> nearestOutside(const GridSnapshot& grid, std::span<const Eigen::Vector3d> points_W,
                                            std::size_t n) {
  const Eigen::Vector3d lo = grid.origin_W;
  const Eigen::Vector3d hi = grid.origin_W + grid.dims.cast<double>() * grid.resolution_m;
  std::vector<std::pair<double, Eigen::Vector3d>> outside;
  for (const Eigen::Vector3d& p : points_W) {
    if (grid.indexOf(p)) continue;
    const Eigen::Vector3d gap = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    outside.emplace_back(gap.squaredNorm(), p);
  }
  const std::size_t keep = std::min(n, outside.size());
  std::partial_sort(outside.begin(), outside.begin() + static_cast<std::ptrdiff_t>(keep), outside.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < keep; ++i) out.push_back(outside[i].second);
  return out;
}

}  // namespace

const char* toString(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kPlanned: return "planned";
    case PlannerStatus::kNothingToGain: return "nothing_to_gain";
    case PlannerStatus::kNoSafePlan: return "no_safe_plan";
    case PlannerStatus::kNoPlanInBudget: return "no_plan_in_budget";
  }
  return "unknown";
}

InformationReward::Config ExplorationPlanner::Config::defaultInformation() {
  // Known for the information reward = decided for the planner: free at the safe set's free
  // threshold (p <= 0.35: two misses of the default grid, -0.8 log-odds), occupied from one hit
  // (0.85 log-odds, p 0.70). Counting cells as unknown until the grid's clamps (p 0.12 / 0.97,
  // four or five observations) made robots re-observe the same cells over and over instead of
  // moving on (measured with solo_explore, docs/planning.md).
  InformationReward::Config c;
  c.known_free_below = 0.35;
  c.known_occupied_above = 0.69;
  // Any evidence decides a cell for the reward: surface cells hit and grazed in turn never
  // settle, and kept ~50 views alive after a room was explored (solo_explore --diagnose: 94 % of
  // the cells still "unknown" lay within 0.1 m of a surface). Unobserved cells (exactly 0.5)
  // remain the information. A cell with evidence is free for the reward only where it is free
  // for the planner (p <= 0.35, two misses more than hits' worth); else it stops the beam. A
  // single miss (p 0.40) is as often a Gaussian's tail cast through a wall as free space: with
  // 0.5 here, the views of an explored start chamber of the tunnel world promised 444 nats, all
  // but 1.3 of them from cells inside the rock (solo_explore --diagnose on a team map).
  c.observed_free_below = c.known_free_below;
  return c;
}

void ExplorationPlanner::Config::validate(config::Issues& issues) const {
  issues.nested("primitives", primitives);
  issues.nested("guided", guided);
  issues.nested("evidence", evidence);
  issues.nested("safe_set", safe_set);
  issues.nested("information", information);
  issues.nested("distance", distance);
  issues.nested("mcts", mcts);
  issues.nested("problem", problem);
  issues.nested("view_library", view_library);
  issues.check(boundary_views >= 0, "boundary_views", "must be >= 0");
  issues.check(frontier_unknown_band >= 0.0 && frontier_unknown_band < 0.5, "frontier_unknown_band",
               "must be in [0, 0.5)");
  issues.check(nothing_to_gain_nats >= 0.0, "nothing_to_gain_nats", "must be >= 0");
  issues.check(never_closer_up_to_m >= 0.0, "never_closer_up_to_m", "must be >= 0 (0: off)");
  issues.check(start_traversable_m >= 0.0, "start_traversable_m", "must be >= 0");
  issues.check(small_view_penalty_m >= 0.0, "small_view_penalty_m", "must be >= 0");
  issues.check(full_view_gain_nats > 0.0, "full_view_gain_nats", "must be > 0");
  // The primitives may climb only inside the camera's vertical field of view (square pixels).
  const CameraModel::Config& cam = information.camera;
  if (cam.width_px > 0 && cam.height_px > 0) {
    const double tan_half_vfov = std::tan(0.5 * cam.horizontal_fov_rad) * cam.height_px / cam.width_px;
    issues.check(primitives.max_climb_slope <= tan_half_vfov, "primitives.max_climb_slope",
                 "must be <= tan(half the camera's vertical field of view) = " + std::to_string(tan_half_vfov) +
                     ", or the robot climbs and descends into cells its camera does not see");
  }
}

ExplorationPlanner::ExplorationPlanner(Config config)
    : config_(std::move(config)),
      primitives_(config_.primitives),
      guided_(config_.guided, primitives_),
      safe_(config_.safe_set),
      information_(config_.information),
      distance_(config_.distance),
      frontier_free_(config_.distance),
      mcts_(config_.mcts) {
  [[maybe_unused]] config::Issues issues;
  config_.validate(issues);
  assert(issues.empty() && "invalid ExplorationPlanner::Config");
}

double ExplorationPlanner::smallViewPenaltyM(double gain_nats) const {
  if (config_.small_view_penalty_m <= 0.0) return 0.0;
  return config_.small_view_penalty_m * std::max(0.0, 1.0 - gain_nats / config_.full_view_gain_nats);
}

DistanceField::Stats ExplorationPlanner::computeViewDistances(const GridSnapshot& grid, const ViewLibrary& library) {
  const Eigen::Vector3d lo = grid.origin_W;
  const Eigen::Vector3d hi = grid.origin_W + grid.dims.cast<double>() * grid.resolution_m;
  std::vector<Eigen::Vector3d> sources_W;
  for (const LibraryView& v : library.viewsInBox(lo, hi)) sources_W.push_back(v.pose.position_W);
  // Only the views nearest the box set the boundary values: the seeding costs boundary cells x
  // outside views, and far views rarely win at any face.
  for (const LibraryView& v : library.nearestOutsideBox(lo, hi, static_cast<std::size_t>(config_.boundary_views)))
    sources_W.push_back(v.pose.position_W);
  return distance_.compute(grid, traversable_, sources_W);
}

DistanceField::Stats ExplorationPlanner::computeGraphDistances(const GridSnapshot& grid, const ViewLibrary& library,
                                                              TravelGraph& graph, const Eigen::Vector3d& start_W) {
  const Eigen::Vector3d lo = grid.origin_W;
  const Eigen::Vector3d hi = grid.origin_W + grid.dims.cast<double>() * grid.resolution_m;
  graph.linkInSight(start_W, safe_);
  std::vector<TravelGraph::Target> targets;
  std::vector<bool> inside;
  for (const LibraryView& v : library.views()) {
    targets.push_back({v.id.value, v.pose.position_W, smallViewPenaltyM(v.gain_nats)});
    inside.push_back(grid.indexOf(v.pose.position_W).has_value());
  }
  graph.verify(targets, safe_);
  graph.claim(start_W);
  const std::vector<bool> reached = graph.solve(targets, inside);

  const std::vector<std::uint8_t>& traversable = traversable_;
  DistanceField::Stats stats;
  std::vector<DistanceField::Seed> seeds;
  std::vector<Eigen::Vector3d> unreached_outside;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (inside[i]) {
      const std::int64_t idx = *grid.indexOf(targets[i].position_W);
      if (traversable[static_cast<std::size_t>(idx)]) {
        // A view a teammate is nearer to counts farther, and so does a view worth little.
        seeds.push_back({idx, graph.claimPenaltyOf(targets[i].id) + targets[i].penalty_m});
        ++stats.interior_sources;
      }
    } else {
      ++stats.outside_views;
      if (!reached[i]) unreached_outside.push_back(targets[i].position_W);
    }
  }
  // The roadmap's nodes in the grid start at their travel distance to a view (the nearest
  // traversable cell within half a metre, when the node's own cell is not).
  for (const int n : graph.nodesInBox(lo, hi)) {
    const double d = graph.distanceAt(n);
    if (!std::isfinite(d)) continue;
    const Eigen::Vector3d& p = graph.position(n);
    const std::int64_t idx = *grid.indexOf(p);
    if (traversable[static_cast<std::size_t>(idx)]) {
      seeds.push_back({idx, d});
      ++stats.roadmap_seeds;
      continue;
    }
    const Eigen::Vector3i c = grid.cellOf(p);
    const int reach = static_cast<int>(std::ceil(0.5 / grid.resolution_m));
    double best = std::numeric_limits<double>::infinity();
    std::int64_t best_idx = -1;
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
          if (!grid.contains(q)) continue;
          const std::int64_t qi = grid.linear(q);
          const double r = (grid.cellCenter_W(q) - p).norm();
          if (traversable[static_cast<std::size_t>(qi)] && r < best) {
            best = r;
            best_idx = qi;
          }
        }
    if (best_idx >= 0 && best <= 0.5) {
      seeds.push_back({best_idx, d + best});
      ++stats.roadmap_seeds;
    }
  }
  const std::size_t roadmap_seed_count = seeds.size();
  stats.boundary_seeds = distance_.appendBoundarySeeds(grid, traversable, unreached_outside, seeds);
  stats.roadmap_nodes = graph.nodeCount();
  stats.accepted_cells = distance_.solve(grid, traversable, seeds);
  // The roadmap may not join the robot to the views it reaches (a teammate's trail it never
  // came near): then every view outside sets the paper's boundary values, so no reachable
  // view is missed.
  if (!std::isfinite(distance_.distance_m(start_W)) && stats.outside_views > static_cast<int>(unreached_outside.size())) {
    std::vector<Eigen::Vector3d> outside;
    for (std::size_t i = 0; i < targets.size(); ++i)
      if (!inside[i]) outside.push_back(targets[i].position_W);
    seeds.resize(roadmap_seed_count);
    stats.boundary_seeds = distance_.appendBoundarySeeds(grid, traversable, outside, seeds);
    stats.accepted_cells = distance_.solve(grid, traversable, seeds);
  }
  return stats;
}

std::int64_t ExplorationPlanner::computeFrontierDistances(const GridSnapshot& grid,
                                                          std::span<const Eigen::Vector3d> outside_frontiers_W,
                                                          DistanceField::Stats& stats) {
  // Frontier cells (free next to unknown) are never safe: they lie within the collision radius
  // of unknown space. Pass 1 marches from them over all free cells; pass 2 marches over the
  // safe set from the safe cells that pass 1 reached within about a collision radius, each
  // starting at its pass-1 distance. So d(x) = safe travel to a frontier's approach point plus
  // the short free-space leg to the frontier. Frontiers of the team's map beyond the grid (E4
  // over the global grid) seed the safe cells on the grid's faces as outside views do.
  std::vector<std::uint8_t> free_mask(static_cast<std::size_t>(grid.size()));
  for (std::size_t i = 0; i < free_mask.size(); ++i)
    free_mask[i] = grid.occupancy[i] <= config_.safe_set.free_max_probability ? 1 : 0;
  const std::vector<std::int64_t> frontier = frontierCells(grid, free_mask, config_.frontier_unknown_band);
  std::vector<DistanceField::Seed> seeds;
  for (const std::int64_t i : frontier) seeds.push_back({i, 0.0});
  frontier_free_.solve(grid, free_mask, seeds);
  seeds.clear();
  const double reach_m = config_.safe_set.collision_radius_m + 2.0 * grid.resolution_m;
  const std::vector<std::uint8_t>& safe_mask = traversable_;
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    const double d = frontier_free_.distanceAt(i);
    if (safe_mask[static_cast<std::size_t>(i)] && d <= reach_m) seeds.push_back({i, d});
  }
  stats = DistanceField::Stats{};
  stats.interior_sources = static_cast<int>(seeds.size());
  const std::vector<Eigen::Vector3d> outside =
      nearestOutside(grid, outside_frontiers_W, static_cast<std::size_t>(config_.boundary_views));
  stats.outside_views = static_cast<int>(outside.size());
  stats.boundary_seeds = distance_.appendBoundarySeeds(grid, safe_mask, outside, seeds);
  stats.accepted_cells = distance_.solve(grid, safe_mask, seeds);
  return static_cast<std::int64_t>(frontier.size());
}

PlanResult ExplorationPlanner::plan(const GridSnapshot& grid, ViewLibrary& library, const PlanRequest& request) {
  const motion::FlatState& start = request.start;
  const double now_s = request.now_s;
  PlanResult result;
  safe_.update(grid);
  // The distance fields run over the safe cells and over the free cells the body stands in: a
  // robot that came closer to a surface than the collision radius (it saw the surface only on
  // arrival) is still where its distances start, not cut off from every view.
  traversable_ = safe_.safeMask();
  const auto p_free = static_cast<float>(config_.safe_set.free_max_probability);
  const Eigen::Vector3i c0 = grid.cellOf(start.position_m);
  const int reach = static_cast<int>(std::ceil(config_.start_traversable_m / grid.resolution_m));
  for (int dz = -reach; dz <= reach; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const Eigen::Vector3i c = c0 + Eigen::Vector3i(dx, dy, dz);
        if (!grid.contains(c) || (grid.cellCenter_W(c) - start.position_m).norm() > config_.start_traversable_m) continue;
        const std::int64_t i = grid.linear(c);
        if (grid.occupancy[static_cast<std::size_t>(i)] <= p_free) traversable_[static_cast<std::size_t>(i)] = 1;
      }

  bool has_target = false;  // somewhere for the distance reward to lead
  const DistanceField* distance = nullptr;
  switch (config_.distance_source) {
    case DistanceSource::kViewLibrary: {
      std::mt19937_64 rng(request.seed ^ kLibrarySeedSalt);
      const auto stamp_ns = static_cast<std::uint64_t>(std::llround(std::max(now_s, 0.0) * 1e9));
      result.view_delta = library.update(grid, safe_, information_, stamp_ns, rng, &result.view_stats);
      result.distance_stats = request.graph ? computeGraphDistances(grid, library, *request.graph, start.position_m)
                                            : computeViewDistances(grid, library);
      has_target = library.size() > 0;
      distance = &distance_;
      break;
    }
    case DistanceSource::kFrontiers:
      result.frontier_cells = computeFrontierDistances(grid, request.outside_frontiers_W, result.distance_stats);
      has_target = result.frontier_cells > 0 || result.distance_stats.outside_views > 0;
      distance = &distance_;
      break;
    case DistanceSource::kNone:
      break;
  }

  PlanConstraints constraints;
  constraints.leave = request.must_leave;
  if (request.evidence)
    constraints.first_action = FirstActionEvidence{request.evidence, config_.evidence, now_s,
                                                   config_.primitives.max_acceleration_mps2, start.position_m};
  if (config_.never_closer_up_to_m > config_.safe_set.collision_radius_m)
    constraints.min_clearance_m = std::min(safe_.clearance_m(start.position_m).value_or(0.0), config_.never_closer_up_to_m);
  ExplorationProblem problem(config_.problem, grid, primitives_, safe_, information_, distance, constraints, &guided_);
  const std::stop_token stop = request.stop;
  const auto mcts = mcts_.plan(
      problem, start,
      TerminationCondition(config_.mcts.iterationBudget(), stop.stop_possible() ? std::function<bool()>([stop] { return stop.stop_requested(); })
                                                                                 : std::function<bool()>{}),
      request.seed);
  result.iterations = mcts.stats.iterations;
  result.status = fromMcts(mcts.status);
  if (mcts.status != PlanStatus::kPlanned) return result;

  std::optional<motion::PolyTrajectory> trajectory = problem.trajectory(now_s, start, mcts.actions);
  assert(trajectory && !trajectory->empty());  // every action was feasible during the search
  result.trajectory = std::move(*trajectory);
  result.execute_until_s = now_s + result.trajectory.segments().front().duration_s;
  result.actions = mcts.actions;
  result.states = mcts.states;
  result.reward = mcts.reward;
  std::vector<ViewPose> views;
  for (std::size_t t = 1; t < mcts.states.size(); ++t) views.push_back({mcts.states[t].position_m, mcts.states[t].yaw_rad});
  result.information_nats = information_.sequence(grid, views);
  if (config_.problem.alpha > 0.0) result.distance_gain_m = problem.distanceGain(mcts.states);
  // A target counts only if the robot can reach it: views (or frontiers) the safe set cannot
  // lead to, e.g. inside shelves, never end the exploration otherwise.
  if (has_target && distance != nullptr) {
    const Eigen::Vector3i start_cell = grid.cellOf(start.position_m);
    has_target = grid.contains(start_cell) && std::isfinite(distance->distanceAt(grid.linear(start_cell)));
  }
  if (!has_target && result.information_nats < config_.nothing_to_gain_nats) result.status = PlannerStatus::kNothingToGain;
  return result;
}

}  // namespace murmur::planning

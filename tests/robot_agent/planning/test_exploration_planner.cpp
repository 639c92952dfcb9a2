#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "robot_agent/planning/exploration_planner.h"
#include "tests/support/config_keys.h"

namespace murmur::planning {
namespace {

constexpr float kFree = 0.1F;       // below the default known-free threshold
constexpr float kOccupied = 0.98F;  // above the known-occupied threshold
constexpr double kRestTol_mps = 1e-9;
constexpr double kRewardRelTol = 1e-9;

bool isWall(const GridSnapshot& g, const Eigen::Vector3i& c) {
  return c.z() <= 1 || c.z() >= g.dims.z() - 2 || c.y() <= 1 || c.y() >= g.dims.y() - 2 || c.x() <= 1 ||
         c.x() >= g.dims.x() - 2;
}

// 12 m x 4 m x 3 m corridor at 0.1 m, walled: explored free behind x = 6 m, unknown beyond.
GridSnapshot corridor(bool all_explored = false) {
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {120, 40, 30}, kFree);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3i c = g.unlinear(i);
    float& o = g.occupancy[static_cast<std::size_t>(i)];
    if (!all_explored && g.cellCenter_W(c).x() >= 6.0) o = 0.5F;
    if (isWall(g, c)) o = kOccupied;
  }
  return g;
}

ExplorationPlanner::Config smallConfig() {
  ExplorationPlanner::Config c;
  c.mcts.iterations = 300;
  c.view_library.n_budget = 32;
  return c;
}

void expectSafeAndAtRest(const PlanResult& r, const GridSnapshot& grid, double now_s) {
  ASSERT_FALSE(r.trajectory.empty());
  SafeSet safe{SafeSet::Config{}};
  safe.update(grid);
  EXPECT_TRUE(safe.isSafe(r.trajectory));
  EXPECT_DOUBLE_EQ(r.trajectory.startTime(), now_s);
  EXPECT_NEAR(r.execute_until_s, now_s + r.trajectory.segments().front().duration_s, 1e-12);
  const motion::FlatState end = *r.trajectory.evaluate(r.trajectory.endTime());
  EXPECT_LT(end.velocity_mps.norm(), kRestTol_mps);
  EXPECT_LT((end.position_m - r.states.back().position_m).norm(), 1e-9);
}

TEST(ExplorationPlanner, CorridorPlanMovesTowardsTheUnknownSafelyAndEndsAtRest) {
  const GridSnapshot grid = corridor();
  ExplorationPlanner planner(smallConfig());
  ViewLibrary library(ViewLibrary::Config{}, 1, 0);
  const motion::FlatState start = restState({3.0, 2.0, 1.5}, M_PI / 2);  // facing the side wall
  const PlanResult r = planner.plan(grid, library, {.start = start, .now_s = 12.0, .seed = 4});
  ASSERT_EQ(r.status, PlannerStatus::kPlanned) << toString(r.status);
  expectSafeAndAtRest(r, grid, 12.0);
  EXPECT_GT(r.states.back().position_m.x(), start.position_m.x() + 0.3);
  EXPECT_GT(r.information_nats, 0.0);
  EXPECT_NEAR(r.reward, r.information_nats + planner.config().problem.alpha * r.distance_gain_m,
              kRewardRelTol * r.reward + 1e-9);
  EXPECT_EQ(r.actions.size(), static_cast<std::size_t>(planner.config().mcts.horizon));
  EXPECT_EQ(r.iterations, planner.config().mcts.iterations);
  // Algorithm 1 found views of the unknown end, and the delta carries them.
  EXPECT_GT(library.size(), 0U);
  EXPECT_EQ(r.view_delta.upsert.size(), library.size());
  EXPECT_EQ(r.view_delta.stamp_ns, 12'000'000'000ULL);
  EXPECT_GT(r.distance_stats.interior_sources, 0);
}

TEST(ExplorationPlanner, FrontierAndNoDistanceBaselinesAlsoHeadForTheUnknown) {
  const GridSnapshot grid = corridor();
  for (const DistanceSource source : {DistanceSource::kFrontiers, DistanceSource::kNone}) {
    ExplorationPlanner::Config c = smallConfig();
    c.distance_source = source;
    ExplorationPlanner planner(c);
    ViewLibrary library(ViewLibrary::Config{}, 1, 0);
    const motion::FlatState start = restState({3.0, 2.0, 1.5}, 0.0);
    const PlanResult r = planner.plan(grid, library, {.start = start, .now_s = 0.0, .seed = 4});
    ASSERT_EQ(r.status, PlannerStatus::kPlanned) << toString(r.status);
    expectSafeAndAtRest(r, grid, 0.0);
    EXPECT_EQ(library.size(), 0U);  // baselines keep no view library
    EXPECT_TRUE(r.view_delta.empty());
    if (source == DistanceSource::kFrontiers) {
      EXPECT_GT(r.frontier_cells, 0);
      // Frontier distances reach the start through the safe set and fall towards x = 6 m.
      const double d_start = planner.distanceField().distance_m(start.position_m);
      ASSERT_TRUE(std::isfinite(d_start));
      EXPECT_LT(planner.distanceField().distance_m({5.0, 2.0, 1.5}), d_start);
      EXPECT_GT(r.distance_gain_m, 0.0);
    } else {
      EXPECT_EQ(r.distance_gain_m, 0.0);
    }
    EXPECT_GT(r.states.back().position_m.x(), start.position_m.x());
  }
}

// E4 over the global grid: the local grid holds no frontier, the team's map has one beyond the
// grid's open +x end. It sets the boundary values (scaled Euclidean distance from the face
// cells), so the robot heads there instead of declaring itself done; a frontier inside the
// box is not taken from the list (the grid's own frontiers are exact there).
TEST(ExplorationPlanner, FrontierBaselineFollowsTheTeamsFrontiersBeyondTheGrid) {
  GridSnapshot grid = corridor(true);
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    const Eigen::Vector3i c = grid.unlinear(i);
    const bool side_wall = c.z() <= 1 || c.z() >= grid.dims.z() - 2 || c.y() <= 1 || c.y() >= grid.dims.y() - 2;
    if (c.x() >= grid.dims.x() - 2 && !side_wall) grid.occupancy[static_cast<std::size_t>(i)] = kFree;
  }
  ExplorationPlanner::Config c = smallConfig();
  c.distance_source = DistanceSource::kFrontiers;
  const motion::FlatState start = restState({3.0, 2.0, 1.5}, 0.0);
  ViewLibrary library(ViewLibrary::Config{}, 1, 0);

  ExplorationPlanner alone(c);
  const PlanResult none = alone.plan(grid, library, {.start = start, .now_s = 0.0, .seed = 4});
  EXPECT_EQ(none.frontier_cells, 0);
  EXPECT_EQ(none.status, PlannerStatus::kNothingToGain) << toString(none.status);
  const std::vector<Eigen::Vector3d> inside_only{{5.0, 2.0, 1.5}};
  EXPECT_EQ(alone.plan(grid, library, {.start = start, .now_s = 0.0, .seed = 4, .outside_frontiers_W = inside_only}).status, PlannerStatus::kNothingToGain);

  ExplorationPlanner planner(c);
  const Eigen::Vector3d target_W(20.0, 2.0, 1.5);
  const std::vector<Eigen::Vector3d> team{{5.0, 2.0, 1.5}, target_W, {40.0, 2.0, 1.5}};
  const PlanResult r = planner.plan(grid, library, {.start = start, .now_s = 0.0, .seed = 4, .outside_frontiers_W = team});
  ASSERT_EQ(r.status, PlannerStatus::kPlanned) << toString(r.status);
  expectSafeAndAtRest(r, grid, 0.0);
  EXPECT_EQ(r.frontier_cells, 0);
  EXPECT_EQ(r.distance_stats.outside_views, 2);
  EXPECT_GT(r.distance_stats.boundary_seeds, 0);
  // A face cell starts at its Euclidean distance to the nearest outside frontier.
  const Eigen::Vector3d face_W = grid.cellCenter_W({grid.dims.x() - 1, 20, 15});
  EXPECT_NEAR(planner.distanceField().distance_m(face_W), (target_W - face_W).norm(), 1e-4);
  const double d_start = planner.distanceField().distance_m(start.position_m);
  ASSERT_TRUE(std::isfinite(d_start));
  // Along the corridor's axis: straight travel to the face plus the face's Euclidean value.
  const Eigen::Vector3d start_cell_W = grid.cellCenter_W(grid.cellOf(start.position_m));
  EXPECT_NEAR(d_start, (target_W - start_cell_W).norm(), 0.01);
  EXPECT_LT(planner.distanceField().distance_m({8.0, 2.0, 1.5}), d_start);
  EXPECT_GT(r.distance_gain_m, 0.0);
  EXPECT_GT(r.states.back().position_m.x(), start.position_m.x() + 0.3);
}

TEST(ExplorationPlanner, NothingToGainWhenEverythingIsExploredAndNoViewRemains) {
  const GridSnapshot grid = corridor(true);
  ExplorationPlanner planner(smallConfig());
  ViewLibrary library(ViewLibrary::Config{}, 1, 0);
  const PlanResult r = planner.plan(grid, library, {.start = restState({3.0, 2.0, 1.5}, 0.0), .now_s = 5.0, .seed = 2});
  EXPECT_EQ(r.status, PlannerStatus::kNothingToGain) << toString(r.status);
  EXPECT_LT(r.information_nats, 1e-9);
  EXPECT_EQ(library.size(), 0U);
  EXPECT_EQ(r.view_stats.accepted, 0);
  expectSafeAndAtRest(r, grid, 5.0);  // still a safe hover plan
}

TEST(ExplorationPlanner, BoxedInStartHasNoSafePlan) {
  GridSnapshot grid = corridor();
  for (float& o : grid.occupancy) o = kOccupied;
  ExplorationPlanner planner(smallConfig());
  ViewLibrary library(ViewLibrary::Config{}, 1, 0);
  const PlanResult r = planner.plan(grid, library, {.start = restState({3.0, 2.0, 1.5}, 0.0), .now_s = 0.0, .seed = 2});
  EXPECT_EQ(r.status, PlannerStatus::kNoSafePlan) << toString(r.status);
  EXPECT_TRUE(r.trajectory.empty());
}

// The stall watchdog's constraint: with a ball to leave, no action of the plan starts and ends
// inside it, so the first one carries the robot out; where only moves within the ball are safe,
// there is no safe plan (without the ball the same start has one: a hover).
TEST(ExplorationPlanner, APlanThatMustLeaveABallHasNoActionStartingAndEndingInsideIt) {
  const GridSnapshot grid = corridor(true);  // nothing to gain: a hover plan would do
  const motion::FlatState start = restState({3.0, 2.0, 1.5}, 0.0);
  const LeaveRegion ball{start.position_m, 0.25};
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    ExplorationPlanner planner(smallConfig());
    ViewLibrary library(ViewLibrary::Config{}, 1, 0);
    const PlanResult r = planner.plan(grid, library, {.start = start, .now_s = 0.0, .seed = seed, .must_leave = ball});
    ASSERT_FALSE(r.trajectory.empty()) << toString(r.status);
    ASSERT_GE(r.states.size(), 2U);
    EXPECT_FALSE(ball.contains(r.states[1].position_m)) << "seed " << seed;
    for (std::size_t t = 0; t + 1 < r.states.size(); ++t)
      EXPECT_FALSE(ball.contains(r.states[t].position_m) && ball.contains(r.states[t + 1].position_m)) << "action " << t;
    expectSafeAndAtRest(r, grid, 0.0);
  }
  // Hemmed in: free only within the collision radius plus 0.15 m of the start.
  GridSnapshot hemmed = grid;
  const double free_m = SafeSet::Config{}.collision_radius_m + 0.15;
  for (std::int64_t i = 0; i < hemmed.size(); ++i)
    if ((hemmed.cellCenter_W(hemmed.unlinear(i)) - start.position_m).norm() > free_m)
      hemmed.occupancy[static_cast<std::size_t>(i)] = kOccupied;
  ExplorationPlanner planner(smallConfig());
  ViewLibrary library(ViewLibrary::Config{}, 1, 0);
  const PlanResult stay = planner.plan(hemmed, library, {.start = start, .now_s = 0.0, .seed = 4});
  EXPECT_FALSE(stay.trajectory.empty()) << toString(stay.status);
  EXPECT_EQ(planner.plan(hemmed, library, {.start = start, .now_s = 0.0, .seed = 4, .must_leave = ball}).status, PlannerStatus::kNoSafePlan);
}

// Least cell clearance over the plan's samples, taken as the safe set takes them (every
// sample_interval_s of each segment, and its end).
double leastClearance(const PlanResult& r, const SafeSet& safe) {
  double least = std::numeric_limits<double>::infinity();
  for (const motion::PolySegment& seg : r.trajectory.segments()) {
    const int n = std::max(1, static_cast<int>(std::ceil(seg.duration_s / safe.config().sample_interval_s)));
    for (int i = 0; i <= n; ++i)
      least = std::min(least, safe.clearance_m(seg.evaluate(seg.duration_s * i / n).position_m).value_or(0.0));
  }
  return least;
}

// The escape planner's rule: with never_closer_up_to_m above the (smaller) collision radius,
// no sample of the plan comes closer to the walls than the start is, up to that bound
// (ExplorationProblem's test shows the actions it rejects).
TEST(ExplorationPlanner, APlanThatMayNotComeCloserKeepsTheStartsClearanceUpToTheBound) {
  const GridSnapshot grid = corridor();
  ExplorationPlanner::Config c = smallConfig();
  c.safe_set.collision_radius_m = 0.35;
  c.never_closer_up_to_m = 0.5;
  SafeSet reference(c.safe_set);
  reference.update(grid);
  const motion::FlatState near_wall = restState({3.0, 0.55, 1.5}, -M_PI / 2);  // facing the wall
  const double c0 = *reference.clearance_m(near_wall.position_m);
  ASSERT_GT(c0, 0.35);
  ASSERT_LT(c0, 0.5);
  // Farther than the bound from everything, the plan only has to keep the bound.
  const motion::FlatState middle = restState({3.0, 2.0, 1.5}, 0.0);
  ASSERT_GT(*reference.clearance_m(middle.position_m), 1.0);
  for (const std::uint64_t seed : {1U, 2U, 3U, 4U}) {
    ExplorationPlanner planner(c);
    ViewLibrary library(ViewLibrary::Config{}, 1, 0);
    const PlanResult r = planner.plan(grid, library, {.start = near_wall, .now_s = 0.0, .seed = seed});
    ASSERT_EQ(r.status, PlannerStatus::kPlanned) << "seed " << seed;
    EXPECT_GE(leastClearance(r, reference), c0) << "seed " << seed;
    const PlanResult m = planner.plan(grid, library, {.start = middle, .now_s = 0.0, .seed = seed});
    ASSERT_EQ(m.status, PlannerStatus::kPlanned) << "seed " << seed;
    EXPECT_GE(leastClearance(m, reference), 0.5) << "seed " << seed;
  }
}

TEST(ExplorationPlanner, DeterministicForAFixedSeed) {
  const GridSnapshot grid = corridor();
  const motion::FlatState start = restState({3.0, 2.0, 1.5}, 0.4);
  PlanResult results[2];
  for (PlanResult& r : results) {
    ExplorationPlanner planner(smallConfig());
    ViewLibrary library(ViewLibrary::Config{}, 1, 0);
    r = planner.plan(grid, library, {.start = start, .now_s = 1.0, .seed = 99});
  }
  EXPECT_EQ(results[0].actions, results[1].actions);
  EXPECT_EQ(results[0].reward, results[1].reward);
  EXPECT_EQ(results[0].view_delta.upsert, results[1].view_delta.upsert);
}

TEST(ExplorationPlanner, ConfigDefaultsAreValidAndNestedKeysArePrefixed) {
  config::Issues issues;
  ExplorationPlanner::Config{}.validate(issues);
  EXPECT_TRUE(issues.empty());
  ExplorationPlanner::Config bad;
  bad.view_library.n_budget = -3;
  bad.boundary_views = -1;
  bad.validate(issues);
  ASSERT_EQ(issues.all().size(), 2U);
  EXPECT_EQ(issues.all()[0].key, "view_library.n_budget");
  EXPECT_EQ(issues.all()[1].key, "boundary_views");
}

// The primitives may climb only inside the camera's vertical field of view: a camera half as
// tall (tan of its vertical half fov 0.375) no longer covers the default slope of 0.6.
TEST(ExplorationPlanner, AClimbSlopeOutsideTheCameraViewIsReported) {
  ExplorationPlanner::Config c;
  c.information.camera.height_px = 120;
  config::Issues issues;
  c.validate(issues);
  ASSERT_EQ(issues.all().size(), 1U);
  EXPECT_EQ(issues.all()[0].key, "primitives.max_climb_slope");
  c.primitives.max_climb_slope = 0.37;
  config::Issues fixed;
  c.validate(fixed);
  EXPECT_TRUE(fixed.empty());
}

TEST(ExplorationPlanner, EveryConfigFieldHasAKey) {
  EXPECT_EQ(testing::keysOf(ViewLibrary::Config{}).size(), 9U);
  const std::vector<std::string> keys = testing::keysOf(ExplorationPlanner::Config{});
  EXPECT_EQ(keys.size(), 63U);
  for (const char* key : {"problem.alpha", "mcts.horizon", "information.camera.beam_stride_px", "evidence.seen_free_radius_m",
                          "evidence.seen_free_half_height_m",
                          "view_library.eps_novelty_nats", "distance_source", "nothing_to_gain_nats"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
  EXPECT_STREQ(enumNames(DistanceSource{})[1].second, "frontiers");
}

}  // namespace
}  // namespace murmur::planning

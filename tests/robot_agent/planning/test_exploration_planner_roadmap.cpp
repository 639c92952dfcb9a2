// The distance reward beyond the local grid: the roadmap's travel distance against the paper's
// straight-line boundary values.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_agent/planning/exploration_planner.h"

namespace murmur::planning {
namespace {

// An 8 x 4 x 2 m grid, occupied but for a corridor along x (y in [1, 3] m, z in [0.2, 1.8] m)
// open at both ends.
GridSnapshot openEndedCorridor() {
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {80, 40, 20}, 0.98F);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d c = g.cellCenter_W(g.unlinear(i));
    if (c.y() > 1.0 && c.y() < 3.0 && c.z() > 0.2 && c.z() < 1.8) g.occupancy[static_cast<std::size_t>(i)] = 0.1F;
  }
  return g;
}

PlanRequest from(const Eigen::Vector3d& start_W, TravelGraph* graph) {
  return PlanRequest{.start = restState(start_W, 0.0),
                     .now_s = 1.0,
                     .seed = 3,
                     .outside_frontiers_W = {},
                     .must_leave = std::nullopt,
                     .evidence = nullptr,
                     .graph = graph};
}

// A teammate's view 3 m beyond the corridor's x = 0 end, reachable only the long way round:
// out of the x = 8 m end and back along a loop the teammate flew (the x = 0 end leads nowhere).
struct LongWayRound : ::testing::Test {
  GridSnapshot grid = openEndedCorridor();
  ViewLibrary library{ViewLibrary::Config{}, 1, 1};
  TravelGraph graph{TravelGraph::Config{}};
  ExplorationPlanner::Config config;

  void SetUp() override {
    config.mcts.iterations = 200;
    config.view_library.n_budget = 8;
    ViewLibraryDelta delta;
    delta.robot = 2;
    delta.incarnation = 1;
    delta.seq = 1;
    delta.stamp_ns = 1;
    delta.upsert.push_back({ViewId::make(2, 1, 1), {{-3.0, 2.0, 1.0}, M_PI}, 20.0});
    library.merge(delta);
    const std::vector<Eigen::Vector3d> loop{{4.0, 2.0, 1.0}, {12.0, 2.0, 1.0}, {12.0, 10.0, 1.0}, {-3.0, 10.0, 1.0}, {-3.0, 2.5, 1.0}};
    std::uint64_t order = 0;
    for (std::size_t i = 0; i + 1 < loop.size(); ++i) {
      const int n = static_cast<int>(std::ceil((loop[i + 1] - loop[i]).norm() / 0.2));
      for (int k = 0; k < n; ++k) graph.addPlace(2 << 16 | 1, order++, loop[i] + (loop[i + 1] - loop[i]) * (double(k) / n));
    }
  }
};

TEST_F(LongWayRound, TheRoadmapLeadsTheLongWayRoundWhereTheStraightLineLeadsIntoTheDeadEnd) {
  {
    ExplorationPlanner planner(config);
    planner.plan(grid, library, from({4.0, 2.0, 1.0}, &graph));
    const DistanceField& d = planner.distanceField();
    EXPECT_LT(d.distance_m({7.0, 2.0, 1.0}), d.distance_m({1.0, 2.0, 1.0}));
    // About 8 + 8 + 15 + 7.5 m of loop from the corridor's far end, then the last half metre.
    EXPECT_GT(d.distance_m({7.0, 2.0, 1.0}), 30.0);
  }
  ExplorationPlanner paper(config);
  paper.plan(grid, library, from({4.0, 2.0, 1.0}, nullptr));
  const DistanceField& d = paper.distanceField();
  EXPECT_LT(d.distance_m({1.0, 2.0, 1.0}), d.distance_m({7.0, 2.0, 1.0}));
}

TEST_F(LongWayRound, AViewOnARoadmapTheRobotIsNotJoinedToStillCounts) {
  // The robot starts away from the teammate's loop (its place at x = 4 m removed): the loop
  // does not reach it, and the straight-line values take over rather than "nothing to gain".
  TravelGraph apart{TravelGraph::Config{}};
  for (int k = 0; k < 40; ++k) apart.addPlace(2 << 16 | 1, k, {-3.0 + 0.2 * k, 10.0, 1.0});
  ExplorationPlanner planner(config);
  const PlanResult r =
      planner.plan(grid, library, from({4.0, 2.0, 1.0}, &apart));
  EXPECT_TRUE(std::isfinite(planner.distanceField().distance_m({4.0, 2.0, 1.0})));
  EXPECT_NE(r.status, PlannerStatus::kNothingToGain);
}

TEST_F(LongWayRound, ARobotNearerAWallThanTheRadiusStillHasItsDistances) {
  // 0.3 m from the corridor's side wall (y = 1 m): its own cell is not safe, the cells of the
  // body's sphere towards the corridor's middle are.
  const Eigen::Vector3d start(4.0, 1.3, 1.0);
  ExplorationPlanner planner(config);
  const PlanResult r = planner.plan(grid, library, from(start, &graph));
  EXPECT_TRUE(std::isfinite(planner.distanceField().distance_m(start)));
  EXPECT_NE(r.status, PlannerStatus::kNothingToGain);
  ExplorationPlanner::Config strict = config;
  strict.start_traversable_m = 0.0;
  ExplorationPlanner cut_off(strict);
  cut_off.plan(grid, library, from(start, &graph));
  EXPECT_FALSE(std::isfinite(cut_off.distanceField().distance_m(start)));
}

}  // namespace
}  // namespace murmur::planning

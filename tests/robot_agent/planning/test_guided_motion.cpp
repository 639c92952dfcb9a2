#include <gtest/gtest.h>

#include <cmath>

#include "robot_agent/planning/exploration_problem.h"
#include "robot_agent/planning/guided_motion.h"
#include "robot_agent/planning/safe_set.h"

namespace murmur::planning {
namespace {

// A 1 m wide corridor (free) along x from x = 0.5 to 6 m at y = 1 m, turning up along y at
// x = 5.5 m; everything else occupied. The field's source is at the far end of the y leg.
struct Corridor {
  GridSnapshot grid = GridSnapshot::filled({0, 0, 0}, 0.1, {70, 70, 20}, 0.9F);
  SafeSet safe{SafeSet::Config{.collision_radius_m = 0.3}};
  DistanceField field{DistanceField::Config{}};
  Eigen::Vector3d source{6.0, 6.5, 1.0};
  MotionPrimitiveLibrary primitives{MotionPrimitiveLibrary::Config{}};

  Corridor() {
    for (int k = 3; k < 17; ++k)
      for (int j = 0; j < 70; ++j)
        for (int i = 0; i < 70; ++i) {
          const Eigen::Vector3d c = grid.cellCenter_W({i, j, k});
          const bool x_leg = c.x() > 0.5 && c.x() < 6.5 && std::abs(c.y() - 1.0) < 0.5;
          const bool y_leg = std::abs(c.x() - 6.0) < 0.5 && c.y() > 0.5 && c.y() < 6.8;
          if (x_leg || y_leg) grid.occupancy[static_cast<std::size_t>(grid.linear({i, j, k}))] = 0.05F;
        }
    safe.update(grid);
    const std::vector<Eigen::Vector3d> sources{source};
    field.compute(grid, safe.safeMask(), sources);
  }
};

GuidedMotion::Config twoSpeeds() {
  GuidedMotion::Config c;
  c.end_speeds_mps = {0.5, 1.0};
  return c;
}

TEST(GuidedMotion, TheDescentPathGoesDownhillToTheSourceRoundTheCorner) {
  Corridor c;
  const Eigen::Vector3d start(1.5, 1.0, 1.0);
  const std::vector<Eigen::Vector3d> path = descentPath(c.field, start, 100.0);
  ASSERT_GT(path.size(), 10U);
  for (std::size_t i = 2; i < path.size(); ++i) {
    EXPECT_LT(c.field.distance_m(path[i]), c.field.distance_m(path[i - 1])) << i;
    EXPECT_TRUE(c.safe.isSafeCell(*c.grid.indexOf(path[i]))) << "on the safe set, " << i;
  }
  EXPECT_LT((path.back() - c.source).norm(), 0.1);
  // Bounded by the length asked for (plus one step).
  const std::vector<Eigen::Vector3d> short_path = descentPath(c.field, start, 1.0);
  double length = 0.0;
  for (std::size_t i = 1; i < short_path.size(); ++i) length += (short_path[i] - short_path[i - 1]).norm();
  EXPECT_GE(length, 1.0);
  EXPECT_LE(length, 1.0 + 0.1 * std::sqrt(3.0));
}

TEST(GuidedMotion, AGuidedActionFollowsTheCorridorAndArrivesAlongIt) {
  Corridor c;
  const GuidedMotion guided(twoSpeeds(), c.primitives);
  ASSERT_EQ(guided.size(), 2);
  const motion::FlatState start = restState({1.5, 1.0, 1.0}, 0.0);
  for (int g = 0; g < guided.size(); ++g)
    for (const PrimitiveEnding ending : {PrimitiveEnding::kMoving, PrimitiveEnding::kStop}) {
      const std::optional<motion::PolySegment> seg = guided.segment(c.field, start, g, ending);
      ASSERT_TRUE(seg) << g;
      EXPECT_TRUE(c.primitives.withinLimits(*seg));
      EXPECT_TRUE(c.safe.isSafe(*seg)) << g;
      const motion::FlatState end = seg->evaluate(seg->duration_s);
      EXPECT_LT(c.field.distance_m(end.position_m), c.field.distance_m(start.position_m) - 0.3);
      // The corridor runs along +x; the l1 field's descent steps diagonally now and then, which
      // the chord behind the end smooths to within this.
      EXPECT_NEAR(std::remainder(end.yaw_rad, 2 * M_PI), 0.0, 0.2);
      if (ending == PrimitiveEnding::kStop) {
        EXPECT_LT(end.velocity_mps.norm(), 1e-9);
      } else {
        EXPECT_NEAR(end.velocity_mps.norm(), guided.config().end_speeds_mps[static_cast<std::size_t>(g)], 1e-9);
        EXPECT_NEAR(std::atan2(end.velocity_mps.y(), end.velocity_mps.x()), end.yaw_rad, 1e-9);  // along the heading
      }
    }
}

TEST(GuidedMotion, ItFliesOnlyWhereTheCameraLooks) {
  Corridor c;
  const GuidedMotion guided(twoSpeeds(), c.primitives);
  // Facing the corridor's wall (+y) at rest: the way down the field runs 90 degrees off the
  // heading, so no guided action; facing along it, both.
  const motion::FlatState sideways = restState({1.5, 1.0, 1.0}, M_PI / 2);
  for (int g = 0; g < guided.size(); ++g) EXPECT_FALSE(guided.segment(c.field, sideways, g, PrimitiveEnding::kMoving));
  // At the source there is nowhere lower: no action.
  EXPECT_FALSE(guided.segment(c.field, restState(c.source, M_PI / 2), 0, PrimitiveEnding::kMoving));
}

TEST(GuidedMotion, TheProblemOffersThemOnlyWithADistanceField) {
  Corridor c;
  const GuidedMotion guided(twoSpeeds(), c.primitives);
  InformationReward information(InformationReward::Config{});
  const ExplorationProblem with(ExplorationProblem::Config{}, c.grid, c.primitives, c.safe, information, &c.field, {},
                                &guided);
  const ExplorationProblem without(ExplorationProblem::Config{}, c.grid, c.primitives, c.safe, information, nullptr, {},
                                   &guided);
  EXPECT_EQ(with.numActions(), c.primitives.size() + 2);
  EXPECT_EQ(without.numActions(), c.primitives.size());
  const motion::FlatState start = restState({1.5, 1.0, 1.0}, 0.0);
  const std::optional<motion::FlatState> end = with.step(start, c.primitives.size() + 1, false);
  ASSERT_TRUE(end);
  const std::vector<int> actions{c.primitives.size() + 1, c.primitives.size() + 1};
  const std::optional<motion::PolyTrajectory> plan = with.trajectory(0.0, start, actions);
  ASSERT_TRUE(plan);
  EXPECT_TRUE(c.safe.isSafe(*plan));
  EXPECT_LT((plan->segments().front().evaluate(plan->segments().front().duration_s).position_m - end->position_m).norm(),
            1e-12);
}

}  // namespace
}  // namespace murmur::planning

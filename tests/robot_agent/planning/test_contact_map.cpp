#include <gtest/gtest.h>

#include "robot_agent/planning/contact_map.h"

namespace murmur::planning {
namespace {

// x(t) = t (1 m/s along +x) from t = 0 to 4 s at z = 1; y, yaw constant.
motion::PolyTrajectory straightLine() {
  motion::PolySegment s;
  s.duration_s = 4.0;
  s.coeffs[0] = {0.0, 1.0, 0.0, 0.0, 0.0, 0.0};
  s.coeffs[2] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  return motion::PolyTrajectory(0.0, {s});
}

motion::PolyTrajectory hovering() {
  motion::PolySegment s;
  s.duration_s = 4.0;
  s.coeffs[0] = {0.5, 0.0, 0.0, 0.0, 0.0, 0.0};
  s.coeffs[2] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  return motion::PolyTrajectory(0.0, {s});
}

GridSnapshot freeGrid() { return GridSnapshot::filled(Eigen::Vector3d(-2.0, -2.0, -1.0), 0.1, {60, 40, 40}, 0.1F); }

TEST(ContactMap, ARobotOnItsPlanMarksNothing) {
  ContactMap contacts(ContactMap::Config{});
  EXPECT_FALSE(contacts.observe(straightLine(), {2.0, 0.0, 1.0}, 2.0));
  EXPECT_TRUE(contacts.centres_W().empty());
}

TEST(ContactMap, ARobotStoppedShortMarksTheBallAheadAlongTheDirectionOfTravel) {
  const ContactMap::Config config;
  ContactMap contacts(config);
  const Eigen::Vector3d stopped(1.0, 0.0, 1.0);  // the plan is at x = 2 by now
  ASSERT_TRUE(contacts.observe(straightLine(), stopped, 2.0));
  ASSERT_EQ(contacts.centres_W().size(), 1U);
  const Eigen::Vector3d expected = stopped + Eigen::Vector3d::UnitX() * config.offset_m;
  EXPECT_LT((contacts.centres_W()[0] - expected).norm(), 1e-9);  // the plan is a straight line

  GridSnapshot grid = freeGrid();
  contacts.apply(grid);
  int marked = 0;
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    const Eigen::Vector3d c = grid.cellCenter_W(grid.unlinear(i));
    const bool inside = (c - expected).norm() <= config.radius_m;
    EXPECT_EQ(grid.occupancy[static_cast<std::size_t>(i)], inside ? 1.0F : 0.1F) << c.transpose();
    if (inside) {
      ++marked;
      // Nothing within the body plus the escape radius of where the robot stands.
      EXPECT_GE((c - stopped).norm(), config.offset_m - config.radius_m - 1e-9);
    }
  }
  EXPECT_GT(marked, 0);
}

// A plan from rest that is blocked at once: the robot never left the plan's start, where the
// plan's velocity is zero; the direction is the plan's way out of that point.
TEST(ContactMap, AContactAtThePlansStartFromRestIsMarkedAlongTheWayItTriedToGo) {
  motion::PolySegment s;
  s.duration_s = 2.0;
  // Starts at rest (no t, t^2 terms) and moves along (1, -1, 0): x(t) > 0 on (0, 2], y = -x.
  s.coeffs[0] = {0.0, 0.0, 0.0, 2.5, -3.75, 1.5};
  s.coeffs[1] = {0.0, 0.0, 0.0, -2.5, 3.75, -1.5};
  s.coeffs[2] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const motion::PolyTrajectory from_rest(0.0, {s});
  ASSERT_LT(from_rest.evaluate(0.0)->velocity_mps.norm(), 1e-12);
  ContactMap contacts(ContactMap::Config{});
  const Eigen::Vector3d start(0.0, 0.0, 1.0);
  ASSERT_TRUE(contacts.observe(from_rest, start, 1.5));
  ASSERT_EQ(contacts.centres_W().size(), 1U);
  const Eigen::Vector3d way = Eigen::Vector3d(1.0, -1.0, 0.0).normalized();
  EXPECT_LT((contacts.centres_W()[0] - (start + way * ContactMap::Config{}.offset_m)).norm(), 1e-9);
}

TEST(ContactMap, RepeatedContactsWithTheSameObstacleAddNoBall) {
  ContactMap contacts(ContactMap::Config{});
  ASSERT_TRUE(contacts.observe(straightLine(), {1.0, 0.0, 1.0}, 2.0));
  ASSERT_TRUE(contacts.observe(straightLine(), {1.01, 0.0, 1.0}, 3.0));
  EXPECT_EQ(contacts.contacts(), 2);
  EXPECT_EQ(contacts.centres_W().size(), 1U);
}

TEST(ContactMap, NoDirectionNoMark) {
  ContactMap contacts(ContactMap::Config{});
  // Off a plan that does not move: it never stopped on that plan, nothing to mark.
  EXPECT_FALSE(contacts.observe(hovering(), {0.0, 0.0, 1.0}, 2.0));
  ContactMap::Config off;
  off.radius_m = 0.0;
  ContactMap disabled(off);
  EXPECT_FALSE(disabled.observe(straightLine(), {1.0, 0.0, 1.0}, 2.0));
}

}  // namespace
}  // namespace murmur::planning

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "robot_agent/planning/contact_map.h"
#include "tests/support/contact_region.h"

namespace murmur::planning {
namespace {

constexpr double kResolutionM = 0.1;

// From `from` (default (0, 0, 1)) at 1 m/s along the unit vector `way` for 4 s; yaw constant.
motion::PolyTrajectory straightLine(const Eigen::Vector3d& way = Eigen::Vector3d::UnitX(),
                                    const Eigen::Vector3d& from = Eigen::Vector3d(0.0, 0.0, 1.0)) {
  motion::PolySegment s;
  s.duration_s = 4.0;
  s.coeffs[0] = {from.x(), way.x(), 0.0, 0.0, 0.0, 0.0};
  s.coeffs[1] = {from.y(), way.y(), 0.0, 0.0, 0.0, 0.0};
  s.coeffs[2] = {from.z(), way.z(), 0.0, 0.0, 0.0, 0.0};
  return motion::PolyTrajectory(0.0, {s});
}

motion::PolyTrajectory hovering() {
  motion::PolySegment s;
  s.duration_s = 4.0;
  s.coeffs[0] = {0.5, 0.0, 0.0, 0.0, 0.0, 0.0};
  s.coeffs[2] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  return motion::PolyTrajectory(0.0, {s});
}

GridSnapshot freeGrid() {
  return GridSnapshot::filled(Eigen::Vector3d(-2.0, -2.0, -1.0), kResolutionM, {60, 40, 40}, 0.1F);
}

bool marked(const GridSnapshot& grid, const Eigen::Vector3d& p_W) {
  return grid.occupancy[static_cast<std::size_t>(grid.linear(grid.cellOf(p_W)))] == 1.0F;
}

TEST(ContactMap, ARobotOnItsPlanMarksNothing) {
  ContactMap contacts(ContactMap::Config{});
  EXPECT_FALSE(contacts.observe(straightLine(), {2.0, 0.0, 1.0}, 2.0));
  EXPECT_TRUE(contacts.known().empty());
  GridSnapshot grid = freeGrid();
  contacts.apply(grid);
  EXPECT_EQ(std::count(grid.occupancy.begin(), grid.occupancy.end(), 1.0F), 0);
}

TEST(ContactMap, ARobotStoppedShortRecordsWhereItStoppedAndTheWayItWent) {
  ContactMap contacts(ContactMap::Config{});
  const Eigen::Vector3d way = Eigen::Vector3d(1.0, 0.5, 0.6).normalized();  // a forward climb
  const Eigen::Vector3d stopped = Eigen::Vector3d(0.0, 0.0, 1.0) + way;     // the plan is 1 m further by now
  ASSERT_TRUE(contacts.observe(straightLine(way), stopped, 2.0));
  ASSERT_EQ(contacts.known().size(), 1U);
  EXPECT_LT((contacts.known()[0].stop_W - stopped).norm(), 1e-12);
  EXPECT_GT(contacts.known()[0].direction_W.dot(way), 1.0 - 1e-9);  // the plan is a straight line
}

// The oracle: points sampled by brute force from where a body of that radius, stopped there,
// could have been touched. Every one of them lies in a cell marked occupied, for a slanted
// direction too, so no later plan keeping the safe set's clearance from occupied cells can
// touch it again.
TEST(ContactMap, EveryPointThatCouldHaveStoppedTheBodyLiesInAMarkedCell) {
  const ContactMap::Config config;
  for (const Eigen::Vector3d& way : {Eigen::Vector3d::UnitX().eval(), Eigen::Vector3d(1.0, 0.5, 0.6).normalized(),
                                     Eigen::Vector3d(-0.3, 1.0, -0.5).normalized()}) {
    ContactMap contacts(config);
    const Eigen::Vector3d stopped = Eigen::Vector3d(0.0, 0.0, 1.0) + 0.8 * way;
    ASSERT_TRUE(contacts.observe(straightLine(way), stopped, 2.0));
    GridSnapshot grid = freeGrid();
    contacts.apply(grid);
    const std::vector<Eigen::Vector3d> region =
        testing::contactRegionSamples(stopped, way, config.body_radius_m, config.reach_m, 4000, 11);
    ASSERT_GT(region.size(), 3000U);
    for (const Eigen::Vector3d& o : region) ASSERT_TRUE(marked(grid, o)) << "way " << way.transpose() << " o " << o.transpose();
  }
}

// ... and no cell the body stood in, or that lies wholly behind it, is marked: the robot can
// still back off the way it came. Nothing far from the region is marked either.
TEST(ContactMap, NoCellInsideTheStandingBodyOrBehindItIsMarked) {
  const ContactMap::Config config;
  const Eigen::Vector3d way = Eigen::Vector3d(1.0, 0.5, 0.6).normalized();
  const Eigen::Vector3d stopped = Eigen::Vector3d(0.0, 0.0, 1.0) + 0.8 * way;
  ContactMap contacts(config);
  ASSERT_TRUE(contacts.observe(straightLine(way), stopped, 2.0));
  GridSnapshot grid = freeGrid();
  contacts.apply(grid);
  const double h = 0.5 * std::sqrt(3.0) * kResolutionM;
  int count = 0;
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    const Eigen::Vector3d c = grid.cellCenter_W(grid.unlinear(i));
    const Eigen::Vector3d v = c - stopped;
    const bool is_marked = grid.occupancy[static_cast<std::size_t>(i)] == 1.0F;
    count += is_marked ? 1 : 0;
    if (v.norm() + h <= config.body_radius_m || v.dot(way) <= -h) EXPECT_FALSE(is_marked) << c.transpose();
    if (v.norm() > config.body_radius_m + config.reach_m + h) EXPECT_FALSE(is_marked) << c.transpose();
  }
  // The marked shell is no more than the cube around it could hold.
  EXPECT_GT(count, 0);
  EXPECT_LT(count, std::pow(2.0 * (config.body_radius_m + config.reach_m + h) / kResolutionM, 3));
  // The way back along the plan is clear.
  for (double t = 0.0; t <= 1.0; t += 0.01) EXPECT_FALSE(marked(grid, stopped - t * way)) << "t " << t;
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
  ASSERT_EQ(contacts.known().size(), 1U);
  const Eigen::Vector3d way = Eigen::Vector3d(1.0, -1.0, 0.0).normalized();
  EXPECT_GT(contacts.known()[0].direction_W.dot(way), 1.0 - 1e-9);
}

// A plan that creeps (0.1 m/s up, as under a slab it barely clears) never gets stale_m ahead
// of a body that stopped on it: it is caught by how far behind the plan's time the body is.
// Stopped lag_s or more before now, it is a contact; closer behind, it is on its plan.
TEST(ContactMap, ABodyStoppedOnACreepingPlanIsCaughtByHowFarBehindThePlansTimeItIs) {
  const ContactMap::Config config;
  const motion::PolyTrajectory creep(0.0, {[] {
                                       motion::PolySegment s;
                                       s.duration_s = 4.0;
                                       s.coeffs[2] = {2.7, 0.1, 0.0, 0.0, 0.0, 0.0};
                                       return s;
                                     }()});
  const double now_s = 0.45;  // the plan is 4.5 cm on from its start: within stale_m
  ASSERT_LT((creep.evaluate(now_s)->position_m - creep.evaluate(0.0)->position_m).norm(), config.stale_m);
  for (const double behind_s : {0.05, 0.15, 0.2, 0.3, 0.35, 0.45}) {
    ContactMap contacts(config);
    const Eigen::Vector3d stopped = creep.evaluate(now_s - behind_s)->position_m;
    EXPECT_EQ(contacts.observe(creep, stopped, now_s), behind_s >= config.lag_s) << "behind " << behind_s << " s";
    if (behind_s < config.lag_s) continue;
    ASSERT_EQ(contacts.known().size(), 1U);
    EXPECT_LT((contacts.known()[0].stop_W - stopped).norm(), 1e-12);
    EXPECT_GT(contacts.known()[0].direction_W.z(), 1.0 - 1e-9);  // the way it tried to go: up
  }
  // A fast plan is caught only by how far behind it the body is: 4 cm at 1 m/s is 0.04 s.
  ContactMap fast(config);
  EXPECT_FALSE(fast.observe(straightLine(), {1.96, 0.0, 1.0}, 2.0));
  EXPECT_TRUE(fast.observe(straightLine(), {1.9, 0.0, 1.0}, 2.0));
}

TEST(ContactMap, RepeatedContactsWithTheSameObstacleAddNone) {
  ContactMap contacts(ContactMap::Config{});
  ASSERT_TRUE(contacts.observe(straightLine(), {1.0, 0.0, 1.0}, 2.0));
  ASSERT_TRUE(contacts.observe(straightLine(), {1.01, 0.0, 1.0}, 3.0));
  EXPECT_EQ(contacts.contacts(), 2);
  EXPECT_EQ(contacts.known().size(), 1U);
  // The same spot another way is another contact.
  ASSERT_TRUE(contacts.observe(straightLine(Eigen::Vector3d::UnitY()), {0.0, 1.0, 1.0}, 2.0));
  ASSERT_TRUE(contacts.observe(straightLine(Eigen::Vector3d::UnitX(), {-1.0, 1.0, 1.0}), {0.0, 1.0, 1.0}, 2.0));
  EXPECT_EQ(contacts.known().size(), 3U);
}

TEST(ContactMap, NoDirectionNoMark) {
  ContactMap contacts(ContactMap::Config{});
  // Off a plan that does not move: it never stopped on that plan, nothing to mark.
  EXPECT_FALSE(contacts.observe(hovering(), {0.0, 0.0, 1.0}, 2.0));
  ContactMap::Config off;
  off.body_radius_m = 0.0;
  ContactMap disabled(off);
  EXPECT_FALSE(disabled.observe(straightLine(), {1.0, 0.0, 1.0}, 2.0));
}

// Several contacts at one stop act as one: the mean way (to back off against) and the hits
// summed; stopped going one way and then going back, there is no straight way off.
TEST(ContactMap, ContactsAtOneStopCombineAndOpposingOnesCancel) {
  ContactMap contacts(ContactMap::Config{});
  const Eigen::Vector3d stop(1.0, 0.0, 1.0);
  ASSERT_TRUE(contacts.observe(straightLine(), stop, 2.0));                                          // +x
  ASSERT_TRUE(contacts.observe(straightLine(), stop, 2.5));                                          // +x again
  ASSERT_TRUE(contacts.observe(straightLine(Eigen::Vector3d::UnitY(), {1.0, -1.0, 1.0}), stop, 2.0));  // +y
  EXPECT_EQ(contacts.hitsAt(stop), 3);
  EXPECT_EQ(contacts.hitsAt({3.0, 0.0, 1.0}), 0);
  const std::optional<ContactMap::Contact> here = contacts.at(stop);
  ASSERT_TRUE(here);
  EXPECT_EQ(here->hits, 3);
  EXPECT_LT((here->direction_W - Eigen::Vector3d(1.0, 1.0, 0.0).normalized()).norm(), 1e-9);
  EXPECT_FALSE(contacts.at({3.0, 0.0, 1.0}));
  // Then going back along -x: -x and +x cancel, only +y is left, and its mean is too short.
  ASSERT_TRUE(contacts.observe(straightLine(-Eigen::Vector3d::UnitX(), {2.0, 0.0, 1.0}), stop, 2.0));
  ASSERT_TRUE(contacts.observe(straightLine(-Eigen::Vector3d::UnitY(), {1.0, 1.0, 1.0}), stop, 2.0));
  EXPECT_FALSE(contacts.at(stop));
  EXPECT_EQ(contacts.hitsAt(stop), 5);
}

}  // namespace
}  // namespace murmur::planning

#include <gtest/gtest.h>

#include "world_sim/motion/collision_checker.h"
#include "world_sim/motion/contact_tracker.h"

namespace murmur::motion {
namespace {

constexpr double kRadiusM = 0.3;
const Eigen::Vector3d kP(1.0, 2.0, 3.0);

TEST(ContactTracker, BeginsOnAStopAndEndsOnceClearOfTheMargin) {
  ContactTracker t(kRadiusM, {});
  const double margin = ContactTracker::Config{}.release_margin_m;
  EXPECT_FALSE(t.update(0.1, kP, false, 1.0));
  EXPECT_TRUE(t.update(0.2, kP, true, kRadiusM + 0.003));  // stopped: begins
  EXPECT_FALSE(t.update(0.3, kP, true, kRadiusM + 0.003));  // stopped again: the same contact
  EXPECT_FALSE(t.update(0.4, kP, false, kRadiusM + 0.5 * margin));  // free but within the margin
  EXPECT_TRUE(t.inContact());
  EXPECT_FALSE(t.update(0.5, kP, false, kRadiusM + 2.0 * margin));  // clear: ends
  EXPECT_FALSE(t.inContact());
  ASSERT_EQ(t.contacts().size(), 1U);
  EXPECT_EQ(t.contacts()[0].ticks, 3);
  EXPECT_FALSE(t.contacts()[0].open);
  EXPECT_DOUBLE_EQ(t.contacts()[0].start_s, 0.2);
  EXPECT_DOUBLE_EQ(t.contacts()[0].nearest_triangle_m, kRadiusM + 0.003);
  EXPECT_EQ(t.contacts()[0].position_W, kP);
}

TEST(ContactTracker, WithinTheMarginButNeverStoppedIsNoContact) {
  ContactTracker t(kRadiusM, {});
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(t.update(0.1 * k, kP, false, kRadiusM + 0.001));
  EXPECT_TRUE(t.contacts().empty());
}

TEST(ContactTracker, FoundWithinTheRadiusBeginsAContact) {
  ContactTracker t(kRadiusM, {});
  EXPECT_TRUE(t.update(0.1, kP, false, kRadiusM - 0.01));
  EXPECT_TRUE(t.inContact());
}

TEST(ContactTracker, AStopAfterTheEndIsANewContact) {
  ContactTracker t(kRadiusM, {});
  t.update(0.1, kP, true, kRadiusM + 0.001);
  t.update(0.2, kP, false, 1.0);
  EXPECT_TRUE(t.update(0.3, kP, true, kRadiusM + 0.001));
  ASSERT_EQ(t.contacts().size(), 2U);
  EXPECT_EQ(t.contacts()[0].ticks, 1);
  EXPECT_TRUE(t.contacts()[1].open);
}

TEST(ContactTracker, MarginMustExceedTheStopResolution) {
  ContactTracker::Config c;
  c.release_margin_m = CollisionChecker::kStopResolutionM;
  murmur::config::Issues issues;
  c.validate(issues);
  ASSERT_EQ(issues.all().size(), 1U);
  EXPECT_EQ(issues.all().front().key, "release_margin_m");
  murmur::config::Issues none;
  ContactTracker::Config{}.validate(none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace murmur::motion

// map_safety::ComponentFilter and mergeFiltered: which components of saved maps take part.
#include <gtest/gtest.h>

#include "deploy/map_safety/component_filter.h"

namespace murmur::map_safety {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

// A component of robot `robot` whose 1-sigma semi-axes are sigma_m.
GaussianComponent component(std::uint16_t robot, std::uint32_t counter, const Eigen::Vector3f& sigma_m, bool in_range) {
  GaussianComponent c;
  c.id = ComponentId::make(robot, 1, counter);
  c.support = 100.0F;
  c.origin_W = Eigen::Vector3f(-2.0F, 0.0F, 0.0F);
  c.mean_W = Eigen::Vector3f(1.0F, 0.0F, 0.0F);
  c.covariance = sigma_m.cwiseAbs2().asDiagonal();
  c.in_range = in_range;
  return c;
}

TEST(ComponentFilter, EachRuleLeavesOutItsComponents) {
  const GaussianComponent thin = component(1, 1, {0.05F, 0.5F, 0.5F}, true);
  const GaussianComponent thick = component(1, 2, {0.3F, 0.5F, 0.5F}, true);
  const GaussianComponent no_return = component(2, 1, {0.4F, 0.5F, 0.5F}, false);
  EXPECT_TRUE(ComponentFilter{}.keeps(thin));
  EXPECT_TRUE(ComponentFilter{}.keeps(no_return));
  EXPECT_FALSE(ComponentFilter{.only_robot = 2}.keeps(thin));
  EXPECT_TRUE(ComponentFilter{.only_robot = 2}.keeps(no_return));
  EXPECT_FALSE(ComponentFilter{.drop_no_return = true}.keeps(no_return));
  EXPECT_TRUE(ComponentFilter{.drop_no_return = true}.keeps(thick));
  const ComponentFilter drop_thick{.drop_thicker_than_m = 0.2};
  EXPECT_TRUE(drop_thick.keeps(thin));
  EXPECT_FALSE(drop_thick.keeps(thick));
  EXPECT_TRUE(drop_thick.keeps(no_return));  // only surface components have a thickness
}

TEST(ComponentFilter, MergingCountsFilteredAndSharedComponentsAsLeftOut) {
  mapping::GmmStore robot_1, robot_2, team;
  const GaussianComponent own = component(1, 1, {0.05F, 0.5F, 0.5F}, true);
  const GaussianComponent shared = component(2, 1, {0.05F, 0.5F, 0.5F}, true);
  const GaussianComponent free_only = component(2, 2, {0.4F, 0.5F, 0.5F}, false);
  for (const GaussianComponent& c : {own, shared}) ASSERT_EQ(robot_1.insert(c), mapping::GmmStore::Status::kOk);
  for (const GaussianComponent& c : {shared, free_only}) ASSERT_EQ(robot_2.insert(c), mapping::GmmStore::Status::kOk);
  const ComponentFilter filter{.drop_no_return = true};
  EXPECT_EQ(mergeFiltered(robot_1, filter, team), 0U);
  EXPECT_EQ(mergeFiltered(robot_2, filter, team), 2U);  // shared is already there, free_only filtered
  EXPECT_EQ(team.size(), 2U);
  EXPECT_NE(team.find(own.id), nullptr);
  EXPECT_NE(team.find(shared.id), nullptr);
}

}  // namespace
}  // namespace murmur::map_safety

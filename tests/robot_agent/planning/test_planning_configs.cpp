#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "robot_agent/planning/exploration_problem.h"
#include "robot_agent/planning/mcts.h"
#include "tests/support/config_keys.h"

namespace murmur::planning {
namespace {

using testing::keysOf;

template <class C>
bool validByDefault() {
  config::Issues issues;
  C{}.validate(issues);
  return issues.empty();
}

TEST(PlanningConfigs, DefaultsAreValidAndEveryFieldHasAKey) {
  EXPECT_TRUE(validByDefault<MotionPrimitiveLibrary::Config>());
  EXPECT_TRUE(validByDefault<SafeSet::Config>());
  EXPECT_TRUE(validByDefault<BeamCsqmi::Config>());
  EXPECT_TRUE(validByDefault<CameraModel::Config>());
  EXPECT_TRUE(validByDefault<InformationReward::Config>());
  EXPECT_TRUE(validByDefault<DistanceField::Config>());
  EXPECT_TRUE(validByDefault<Mcts::Config>());
  EXPECT_TRUE(validByDefault<ExplorationProblem::Config>());
  EXPECT_EQ(keysOf(MotionPrimitiveLibrary::Config{}).size(), 10U);
  EXPECT_EQ(keysOf(SafeSet::Config{}).size(), 5U);
  EXPECT_EQ(keysOf(DistanceField::Config{}).size(), 1U);
  EXPECT_EQ(keysOf(Mcts::Config{}).size(), 4U);
  EXPECT_EQ(keysOf(ExplorationProblem::Config{}).size(), 3U);
  const std::vector<std::string> info = keysOf(InformationReward::Config{});
  ASSERT_EQ(info.size(), 5U + 3U + 4U);  // camera, csqmi, own fields
  EXPECT_EQ(info.front(), "camera.width_px");
  EXPECT_EQ(info.back(), "observed_free_below");
}

TEST(PlanningConfigs, BadNestedValuesAreReportedWithTheirPath) {
  InformationReward::Config c;
  c.csqmi.range_noise_sigma_m = 0.0;
  config::Issues issues;
  c.validate(issues);
  ASSERT_EQ(issues.all().size(), 1U);
  EXPECT_EQ(issues.all()[0].key, "csqmi.range_noise_sigma_m");
  SafeSet::Config s;
  s.truncation_m = 0.1;
  config::Issues safe_issues;
  s.validate(safe_issues);
  EXPECT_EQ(safe_issues.all().size(), 1U);
}

}  // namespace
}  // namespace murmur::planning

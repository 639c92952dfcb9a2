#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/shared_data.h"
#include "world_sim/scene/world_config.h"

namespace murmur::scene {
namespace {

// The Gazebo warehouse lives beside the repo, in ../shared/data (not part of the project).
const std::string kWorlds = testing::sharedDataDir() + "/worlds/aws_small_warehouse/worlds/";
constexpr double kBoundsTolM = 0.1;  // "about 14.0 x 20.9 x 10.2 m"

bool haveData(const std::string& path) {
  if (std::filesystem::exists(path)) return true;
  // In CI the data must be there: a missing file is a failure, not a skip.
  if (std::getenv("CI") != nullptr) ADD_FAILURE() << "missing test data in CI: " << path;
  return false;
}

World load(const std::string& file) {
  WorldConfig config;
  config.kind = WorldKind::kSdf;
  config.path = kWorlds + file;
  return loadWorld(config);
}

TEST(AwsWarehouse, RoofedWorldLoadsAllPlacementsWithExpectedBounds) {
  if (!haveData(kWorlds + "small_warehouse.world")) GTEST_SKIP() << "AWS warehouse not found under " << kWorlds;
  const World world = load("small_warehouse.world");
  EXPECT_EQ(world.models.size(), 26U);
  const Eigen::Vector3d size = world.bounds_W.sizes();
  EXPECT_NEAR(size.x(), 14.0, kBoundsTolM);
  EXPECT_NEAR(size.y(), 20.9, kBoundsTolM);
  EXPECT_NEAR(size.z(), 10.2, kBoundsTolM);
  for (const ModelPlacement& m : world.models) EXPECT_GT(m.triangle_count, 0U) << m.name;
}

TEST(AwsWarehouse, NoRoofWorldLoadsEveryPlacementButTheRoof) {
  if (!haveData(kWorlds + "no_roof_small_warehouse.world")) GTEST_SKIP() << "AWS warehouse not found under " << kWorlds;
  const World world = load("no_roof_small_warehouse.world");
  // 26 placements minus the roof, which this file comments out.
  EXPECT_EQ(world.models.size(), 25U);
  const Eigen::Vector3d size = world.bounds_W.sizes();
  EXPECT_NEAR(size.x(), 14.0, kBoundsTolM);
  EXPECT_NEAR(size.y(), 20.9, kBoundsTolM);
  for (const ModelPlacement& m : world.models) EXPECT_GT(m.triangle_count, 0U) << m.name;
  std::cout << "no-roof bounds " << world.bounds_W.min().transpose() << " .. " << world.bounds_W.max().transpose()
            << ", " << world.mesh.triangleCount() << " triangles\n";
}

}  // namespace
}  // namespace murmur::scene

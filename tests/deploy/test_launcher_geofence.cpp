#include <gtest/gtest.h>

#include "common/config/scenario_document.h"
#include "deploy/launcher/launcher.h"
#include "world_sim/scene/world_config.h"

namespace murmur::launch {
namespace {

// The scenario's own geofence stays; without one, the world's bounds become it.
TEST(LauncherGeofence, WithoutOneTheWorldsBoundsAreTheGeofence) {
  LaunchConfig config;
  config::ScenarioDocument::parse("world: {kind: procedural, procedural: {size_m: [24.0, 16.0, 5.0]}}").read(config);
  ASSERT_FALSE(config.planning.hasGeofence());
  const std::vector<std::string> fence = defaultGeofence(config.world, config.planning);
  ASSERT_EQ(fence.size(), 2U);
  const scene::World world = scene::loadWorld(config.world);
  LaunchConfig fenced;
  config::ScenarioDocument::parse("world: {kind: procedural, procedural: {size_m: [24.0, 16.0, 5.0]}}", fence).read(fenced);
  ASSERT_TRUE(fenced.planning.hasGeofence());
  EXPECT_TRUE(fenced.planning.geofence_min_m.isApprox(world.bounds_W.min(), 1e-6));
  EXPECT_TRUE(fenced.planning.geofence_max_m.isApprox(world.bounds_W.max(), 1e-6));
  EXPECT_TRUE(defaultGeofence(fenced.world, fenced.planning).empty());
}

TEST(LauncherGeofence, AWorldThatDoesNotLoadIsAnErrorNamingTheFile) {
  LaunchConfig config;
  config::ScenarioDocument::parse("world: {kind: mesh, path: /nonexistent/mine.obj}").read(config);
  try {
    defaultGeofence(config.world, config.planning);
    FAIL() << "no error";
  } catch (const scene::WorldLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mine.obj"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace murmur::launch

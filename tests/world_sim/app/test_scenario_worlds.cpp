// The office, tunnels and CPR office scenarios as world_sim reads them: the world loads, the
// robots start where the scenario means them to, and the geofence matches the world.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "common/config/scenario_document.h"
#include "tests/support/shared_data.h"
#include "world_sim/app/robot_fleet.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/render/depth_renderer.h"

namespace murmur::world_sim {
namespace {

constexpr double kFenceTolM = 0.1;   // the scenarios round the world's box outwards to 0.1 m
constexpr double kFloatTolM = 1e-3;  // vertices are floats

/// The planning keys of the scenario this test checks (the robots own the section).
struct Fence {
  static constexpr bool kPartOfSection = true;
  Eigen::Vector3d geofence_min_m{1.0, 1.0, 1.0};
  Eigen::Vector3d geofence_max_m{-1.0, -1.0, -1.0};
  template <class V>
  void visitFields(V& v) {
    v("geofence_min_m", geofence_min_m);
    v("geofence_max_m", geofence_max_m);
  }
};
struct FenceSection {
  Fence planning;
  template <class V>
  void visitFields(V& v) {
    v("planning", planning);
  }
};

struct Scenario {
  WorldSimConfig config;
  Eigen::AlignedBox3d fence_W;
  scene::World world;
};

/// `world_path`: the world file to load instead of the scenario's ("" = the scenario's own).
Scenario load(const std::string& name, const std::string& world_path = "") {
  const auto doc = config::ScenarioDocument::loadFile(MURMUR_SOURCE_DIR "/deploy/scenarios/" + name);
  Scenario s;
  doc.read(s.config);
  if (!world_path.empty()) s.config.world.path = world_path;
  FenceSection fence;
  doc.read(fence);
  s.fence_W = Eigen::AlignedBox3d(fence.planning.geofence_min_m, fence.planning.geofence_max_m);
  s.world = scene::loadWorld(s.config.world.resolved([&](const std::string& p) { return doc.resolvePath(p); }));
  return s;
}

void expectFenceIsTheWorldsBox(const Scenario& s) {
  EXPECT_LT((s.fence_W.min() - s.world.bounds_W.min()).cwiseAbs().maxCoeff(), kFenceTolM) << s.fence_W.min().transpose();
  EXPECT_LT((s.fence_W.max() - s.world.bounds_W.max()).cwiseAbs().maxCoeff(), kFenceTolM) << s.fence_W.max().transpose();
  const Eigen::AlignedBox3d grown(s.fence_W.min().array() - kFloatTolM, s.fence_W.max().array() + kFloatTolM);
  EXPECT_TRUE(grown.contains(s.world.bounds_W));
}

TEST(ScenarioWorlds, ProceduralOfficeAndTunnelsStartInTheirStartRegions) {
  for (const auto& [file, duration_s] : {std::pair{"office.yaml", 900.0}, std::pair{"tunnels.yaml", 1800.0}}) {
    const Scenario s = load(file);
    EXPECT_EQ(s.config.common.team.robots, 3) << file;
    EXPECT_DOUBLE_EQ(s.config.common.duration_s, duration_s) << file;
    expectFenceIsTheWorldsBox(s);
    ASSERT_TRUE(s.world.start_region_W.has_value()) << file;
    const motion::CollisionChecker checker(s.world.mesh, s.config.sim.collision);
    const RobotFleet fleet(checker, s.config.sim, s.world, s.config.common.team.robots);
    for (std::uint16_t r = 1; r <= 3; ++r) {
      const Eigen::Vector3d p = fleet.body(r).state().position_W;
      EXPECT_TRUE(s.world.start_region_W->contains(p)) << file << " robot " << r << " at " << p.transpose();
      EXPECT_TRUE(checker.isFree(p)) << file << " robot " << r;
    }
  }
}

TEST(ScenarioWorlds, CprOfficeStartsInsideTheBuildingBelowTheWallTops) {
  const std::string mesh = testing::sharedDataDir() + "/worlds/cpr_office/cpr_office_gazebo/meshes/office.dae";
  if (!std::filesystem::exists(mesh)) {
    if (std::getenv("CI") != nullptr) ADD_FAILURE() << "missing test data in CI: " << mesh;
    GTEST_SKIP() << "CPR office not found at " << mesh;
  }
  const Scenario s = load("cpr_office.yaml", mesh);  // the shared worlds may be elsewhere ($MURMUR_SHARED_DATA)
  EXPECT_EQ(s.config.common.team.robots, 3);
  EXPECT_DOUBLE_EQ(s.config.common.duration_s, 600.0);
  EXPECT_FALSE(s.world.start_region_W.has_value());
  // The fence spans the building in x and y, but stops below the walls' tops (no ceiling).
  EXPECT_LT((s.fence_W.min() - s.world.bounds_W.min()).head<2>().cwiseAbs().maxCoeff(), kFenceTolM);
  EXPECT_LT((s.fence_W.max() - s.world.bounds_W.max()).head<2>().cwiseAbs().maxCoeff(), kFenceTolM);
  EXPECT_LT(s.fence_W.max().z(), s.world.bounds_W.max().z() - 0.05);
  EXPECT_TRUE(s.config.sim.start_poses.empty());
  ASSERT_TRUE(s.config.sim.start_sampler.hasRegion());
  const Eigen::AlignedBox3d region(s.config.sim.start_sampler.region_min_m, s.config.sim.start_sampler.region_max_m);
  const motion::CollisionChecker checker(s.world.mesh, s.config.sim.collision);
  const render::DepthRenderer rays(s.world.mesh, {});
  for (std::uint64_t seed = 101; seed <= 105; ++seed) {  // the experiment's trials
    BodiesSection sim = s.config.sim;
    sim.start_seed = seed;
    const RobotFleet fleet(checker, sim, s.world, 3);  // throws if fewer than 3 starts are found
    for (std::uint16_t r = 1; r <= 3; ++r) {
      const Eigen::Vector3d p = fleet.body(r).state().position_W;
      EXPECT_TRUE(s.fence_W.contains(p)) << "seed " << seed << " robot " << r;
      EXPECT_TRUE(region.contains(p)) << "seed " << seed << " robot " << r;
      // Clear of furniture by the launch margin, and over the building's floor.
      EXPECT_GT(checker.clearance(p, 2.0), checker.config().radius_m + sim.start_sampler.clearance_margin_m);
      const auto down = rays.castRay(p, -Eigen::Vector3d::UnitZ(), 10.0);
      ASSERT_TRUE(down) << "seed " << seed << " robot " << r;
      EXPECT_NEAR(p.z() - *down, 0.0, 0.01) << "seed " << seed << " robot " << r;
    }
  }
}

}  // namespace
}  // namespace murmur::world_sim

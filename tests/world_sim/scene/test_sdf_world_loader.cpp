#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "world_sim/scene/mesh_file_loader.h"
#include "world_sim/scene/sdf_world_loader.h"
#include "world_sim/scene/world_config.h"

namespace murmur::scene {
namespace {

constexpr double kVertexTolM = 1e-5;  // float storage of metre-scale coordinates
const std::string kData = MURMUR_SOURCE_DIR "/tests/world_sim/scene/data/";

const ModelPlacement& find(const World& world, const std::string& name) {
  auto it = std::find_if(world.models.begin(), world.models.end(), [&](const auto& m) { return m.name == name; });
  EXPECT_NE(it, world.models.end()) << name;
  return *it;
}

Eigen::AlignedBox3d modelBounds(const World& world, const ModelPlacement& m) {
  Eigen::AlignedBox3d box;
  for (std::size_t t = m.first_triangle; t < m.first_triangle + m.triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) box.extend(world.mesh.corner(t, k));
  }
  return box;
}

/// Every vertex of an axis-aligned box model must sit on one of the expected box corners.
void expectBox(const World& world, const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const ModelPlacement& m = find(world, name);
  ASSERT_EQ(m.triangle_count, 12U) << name;
  const Eigen::AlignedBox3d box = modelBounds(world, m);
  EXPECT_LT((box.max() - hi).norm(), kVertexTolM) << name << " max " << box.max().transpose();
  EXPECT_LT((box.min() - lo).norm(), kVertexTolM) << name << " min " << box.min().transpose();
  for (std::size_t t = m.first_triangle; t < m.first_triangle + m.triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = world.mesh.corner(t, k);
      for (int a = 0; a < 3; ++a) {
        EXPECT_LT(std::min(std::abs(p[a] - lo[a]), std::abs(p[a] - hi[a])), kVertexTolM) << name << " " << p.transpose();
      }
    }
  }
}

TEST(SdfWorldLoader, RollPitchYawIsExtrinsicXyz) {
  const double r = 0.3, p = -0.7, y = 1.1;
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y), sy = std::sin(y);
  Eigen::Matrix3d expected;  // Rz(y) Ry(p) Rx(r) written out (SDF specification)
  expected << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, sy * cp, sy * sp * sr + cy * cr,
      sy * sp * cr - cy * sr, -sp, cp * sr, cp * cr;
  EXPECT_LT((poseFromXyzRpy(0, 0, 0, r, p, y).linear() - expected).norm(), 1e-12);
}

TEST(SdfWorldLoader, NestedPosesAndScalePlaceBoxesAtKnownWorldPoses) {
  const World world = SdfWorldLoader().load(kData + "worlds/nested.world");
  ASSERT_EQ(world.models.size(), 4U);
  // include pose (1,2,0, yaw 90) * link (0,0,1) * visual (0.5,0,0) * scale (2,1,0.5) on a unit cube:
  // centre (1, 2.5, 1), extents rotated to (1, 2, 0.5).
  expectBox(world, "box_a", {0.5, 1.5, 0.75}, {1.5, 3.5, 1.25});
  // model wrapping an include: outer pose (-3,0,0), centre (-2.5, 0, 1), extents (2, 1, 0.5).
  expectBox(world, "wrapped", {-3.5, -0.5, 0.75}, {-1.5, 0.5, 1.25});
  // outer (10,0,0) * inner (0,5,0) * link (0,0,1) * visual (0.5,0,0, roll 90, yaw 90) on a 1x2x3 box:
  // R maps x->y, y->z, z->x, so extents become (3, 1, 2) around (10.5, 5, 1).
  expectBox(world, "outer", {9.0, 4.5, 0.0}, {12.0, 5.5, 2.0});
  EXPECT_TRUE(find(world, "outer").is_static);
  EXPECT_TRUE(find(world, "box_a").is_static);
  EXPECT_EQ(find(world, "box_a").source, "model://test_box");
  EXPECT_NEAR(find(world, "box_a").T_W_M.translation().y(), 2.0, 1e-12);
  const Eigen::AlignedBox3d ground = modelBounds(world, find(world, "ground"));
  EXPECT_NEAR(ground.min().z(), 0.0, kVertexTolM);
  EXPECT_NEAR(ground.max().z(), 0.0, kVertexTolM);
  EXPECT_NEAR(ground.sizes().x(), 20.0, kVertexTolM);
}

TEST(SdfWorldLoader, UnsupportedGeometryIsSkippedWithAWarning) {
  const World world = SdfWorldLoader().load(kData + "worlds/nested.world");
  ASSERT_EQ(world.warnings.size(), 1U);
  EXPECT_NE(world.warnings[0].find("heightmap"), std::string::npos) << world.warnings[0];
  EXPECT_NE(world.warnings[0].find("ground"), std::string::npos) << world.warnings[0];
}

TEST(SdfWorldLoader, GazeboDefaultIncludesNeedNoInstall) {
  const World world = SdfWorldLoader().load(kData + "worlds/gazebo_defaults.world");
  ASSERT_EQ(world.models.size(), 2U);  // the sun and the lamp are lights: nothing to draw
  expectBox(world, "crate", {3.5, -2.5, 1.25}, {5.5, -1.5, 1.75});
  // The 100 x 100 m plane is cut to the crate's footprint plus 1 m.
  const ModelPlacement& ground = find(world, "ground_plane");
  EXPECT_EQ(ground.source, "model://ground_plane");
  EXPECT_EQ(ground.triangle_count, 2U);
  const Eigen::AlignedBox3d box = modelBounds(world, ground);
  EXPECT_LT((box.min() - Eigen::Vector3d(2.5, -3.5, 0.0)).norm(), kVertexTolM) << box.min().transpose();
  EXPECT_LT((box.max() - Eigen::Vector3d(6.5, -0.5, 0.0)).norm(), kVertexTolM) << box.max().transpose();
  ASSERT_EQ(world.warnings.size(), 1U);
  EXPECT_NE(world.warnings[0].find("ground_plane"), std::string::npos) << world.warnings[0];
}

TEST(SdfWorldLoader, GroundsAloneKeepTheirGazeboSizes) {
  const World world = SdfWorldLoader().load(kData + "worlds/asphalt_only.world");
  ASSERT_EQ(world.models.size(), 2U);
  expectBox(world, "asphalt_plane", {-100.0, -100.0, -0.05}, {100.0, 100.0, 0.05});
  const Eigen::AlignedBox3d lower = modelBounds(world, find(world, "lower_ground"));
  EXPECT_LT((lower.min() - Eigen::Vector3d(-50.0, -50.0, -1.0)).norm(), kVertexTolM) << lower.min().transpose();
  EXPECT_LT((lower.max() - Eigen::Vector3d(50.0, 50.0, -1.0)).norm(), kVertexTolM) << lower.max().transpose();
  EXPECT_TRUE(world.warnings.empty());
}

TEST(SdfWorldLoader, AModelFolderOfTheSameNameWinsOverABuiltin) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("models_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "ground_plane");
  std::ofstream(dir / "ground_plane" / "model.sdf")
      << "<sdf version='1.6'><model name='ground_plane'><link name='l'><visual name='v'><geometry><box><size>2 2 2</size>"
         "</box></geometry></visual></link></model></sdf>";
  SdfWorldLoader::Config config;
  config.model_paths = {dir.string()};
  const World world = SdfWorldLoader(config).load(kData + "worlds/gazebo_defaults.world");
  expectBox(world, "ground_plane", {-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0});
  EXPECT_TRUE(world.warnings.empty());
  std::filesystem::remove_all(dir);
}

TEST(SdfWorldLoader, ModelConfigNamesTheSdfFile) {
  const World world = SdfWorldLoader().load(kData + "worlds/config_named.world");
  ASSERT_EQ(world.models.size(), 1U);
  expectBox(world, "config_named", {-1.0, -1.0, 0.0}, {1.0, 1.0, 2.0});
}

TEST(SdfWorldLoader, MissingModelNamesTheModelAndFile) {
  try {
    SdfWorldLoader().load(kData + "worlds/missing_model.world");
    FAIL() << "expected WorldLoadError";
  } catch (const WorldLoadError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_model"), std::string::npos) << what;
    EXPECT_NE(what.find("missing_model.world"), std::string::npos) << what;
  }
}

TEST(SdfWorldLoader, MissingMeshNamesTheMeshAndModel) {
  try {
    SdfWorldLoader().load(kData + "worlds/missing_mesh.world");
    FAIL() << "expected WorldLoadError";
  } catch (const WorldLoadError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("absent.dae"), std::string::npos) << what;
    EXPECT_NE(what.find("broken_mesh"), std::string::npos) << what;
  }
}

TEST(SdfWorldLoader, MalformedAndAbsentFilesThrow) {
  EXPECT_THROW(SdfWorldLoader().load(kData + "worlds/malformed.world"), WorldLoadError);
  EXPECT_THROW(SdfWorldLoader().load(kData + "worlds/does_not_exist.world"), WorldLoadError);
  WorldConfig mesh = worldConfigFromPath(kData + "models/test_box/meshes/absent.obj");
  EXPECT_THROW(loadWorld(mesh), WorldLoadError);
}

TEST(MeshFileLoader, ColladaUnitsAppliedAndUpAxisIgnored) {
  // Triangle (100,0,0), (0,200,0), (0,0,300) cm under a node translated by 10 cm along x, Z_UP.
  const TriangleMesh mesh = loadMeshFile(kData + "meshes/z_up_centimetres.dae");
  ASSERT_EQ(mesh.triangleCount(), 1U);
  const Eigen::Vector3d expected[3] = {{1.1, 0.0, 0.0}, {0.1, 2.0, 0.0}, {0.1, 0.0, 3.0}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d p = mesh.corner(0, k);
    bool found = false;
    for (const Eigen::Vector3d& e : expected) found = found || (p - e).norm() < kVertexTolM;
    EXPECT_TRUE(found) << p.transpose();
  }
}

// Debian's assimp 5.2 reads address 0 on this malformed Collada file (found by fuzzing,
// tests/fuzz/regressions/mesh_file/collada_importer_null_read; its first byte picks the
// format). The importer runs in a child process, so this is an error naming the file.
TEST(MeshFileLoader, AFileThatCrashesTheImporterIsAnErrorNamingTheFile) {
  std::ifstream in(MURMUR_SOURCE_DIR "/tests/fuzz/regressions/mesh_file/collada_importer_null_read", std::ios::binary);
  std::stringstream read;
  read << in.rdbuf();
  const std::string bytes = read.str();
  ASSERT_GT(bytes.size(), 1U);
  const std::string path = ::testing::TempDir() + "importer_crash_" + std::to_string(::getpid()) + ".dae";
  std::ofstream(path, std::ios::binary) << bytes.substr(1);
  try {
    (void)loadMeshFile(path);
    FAIL() << "expected WorldLoadError";
  } catch (const WorldLoadError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("crashed"), std::string::npos) << what;
  }
  std::remove(path.c_str());
  // The loader still works after it (the crash was the child's).
  EXPECT_EQ(loadMeshFile(kData + "meshes/z_up_centimetres.dae").triangleCount(), 1U);
}

TEST(LoadWorld, SingleMeshFileIsAWorld) {
  const World world = loadWorld(worldConfigFromPath(kData + "models/test_box/meshes/unit_box.obj"));
  ASSERT_EQ(world.models.size(), 1U);
  EXPECT_EQ(world.mesh.triangleCount(), 12U);
  EXPECT_LT((world.bounds_W.max() - Eigen::Vector3d::Constant(0.5)).norm(), kVertexTolM);
}

}  // namespace
}  // namespace murmur::scene

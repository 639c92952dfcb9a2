// The map_safety executable: --version and --help, a clear error naming a missing or corrupt
// file with a non-zero exit, and on good input the same counts as the core on the same world.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "deploy/map_safety/map_safety.h"
#include "robot_agent/mapping/gmm/gmm_file.h"
#include "world_sim/scene/primitives.h"

namespace murmur {
namespace {

constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;

struct ToolRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A folder with a world (a 1 m block as OBJ), a scenario reading it with a 4 m local grid, and
// a saved map of the block's face plus free beams through it.
class MapSafetyTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(MURMUR_BINARY_DIR) / "Testing" / ("map_safety-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "maps");
    std::ofstream obj(dir_ / "block.obj");
    for (std::size_t v = 0; v < mesh_.vertexCount(); ++v)
      obj << "v " << std::setprecision(9) << mesh_.vertices[3 * v] << ' ' << mesh_.vertices[3 * v + 1] << ' '
          << mesh_.vertices[3 * v + 2] << '\n';
    for (std::size_t t = 0; t < mesh_.triangleCount(); ++t)
      obj << "f " << mesh_.indices[3 * t] + 1 << ' ' << mesh_.indices[3 * t + 1] + 1 << ' ' << mesh_.indices[3 * t + 2] + 1 << '\n';
    writeScenario("scenario.yaml", "block.obj");
    mapping::GmmStore store;
    for (std::uint32_t k = 1; k <= 2; ++k) {
      mapping::GaussianComponent c;
      c.id = mapping::ComponentId::make(1, 1, k);
      c.support = 4000.0F;
      c.origin_W = Eigen::Vector3f(-0.9F, 0.0F, 0.0F);
      c.mean_W = Eigen::Vector3f(k == 1 ? 1.02F : 2.9F, 0.0F, 0.0F);  // the face, and no-return behind the block
      c.covariance = Eigen::Vector3f(1e-4F, 0.36F, 0.36F).asDiagonal();
      c.in_range = k == 1;
      ASSERT_EQ(store.insert(c), mapping::GmmStore::Status::kOk);
    }
    ASSERT_TRUE(mapping::GmmFile::save(path("maps/robot_1.gmm"), store).ok);
    store_ = std::move(store);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void writeScenario(const std::string& name, const std::string& world_path) const {
    std::ofstream(dir_ / name) << "world: {kind: mesh, path: " << world_path << "}\n"
                               << "mapping:\n  grid: {size_x_cells: 40, size_y_cells: 40, size_z_cells: 40}\n";
  }

  ToolRun run(const std::vector<std::string>& args) const {
    std::ostringstream command;
    command << "'" << MURMUR_BINARY_DIR << "/bin/map_safety'";
    for (const std::string& a : args) command << " '" << a << "'";
    command << " >'" << path("out.txt") << "' 2>'" << path("err.txt") << "'";
    const int raw = std::system(command.str().c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "out.txt"), slurp(dir_ / "err.txt")};
  }

  scene::TriangleMesh mesh_ = scene::makeBoxBetween({1.02, -2.5, -2.5}, {2.02, 2.5, 2.5});
  mapping::GmmStore store_;
  std::filesystem::path dir_;
};

TEST_F(MapSafetyTool, PrintsItsVersionAndAHelpListingEveryOption) {
  const ToolRun version = run({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("map_safety ", 0), 0U) << version.out;
  const ToolRun help = run({"--help"});
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--scenario", "--map", "--at", "--tile", "--list", "--blame", "--only-robot", "--drop-no-return",
                             "--drop-thicker-than", "--set", "--version", "Example"})
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
}

TEST_F(MapSafetyTool, AMissingMapFailsNamingIt) {
  const ToolRun r = run({"-s", path("scenario.yaml"), "--map", path("maps/robot_9.gmm"), "--at", "1,0,0"});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find(path("maps/robot_9.gmm")), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(MapSafetyTool, ACorruptMapFailsNamingIt) {
  std::ofstream(dir_ / "maps" / "robot_2.gmm") << "not a map";
  const ToolRun r = run({"-s", path("scenario.yaml"), "--map", path("maps/robot_1.gmm"), "--map", path("maps/robot_2.gmm"), "--tile"});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find(path("maps/robot_2.gmm")), std::string::npos) << r.err;
}

TEST_F(MapSafetyTool, AMissingWorldOrScenarioFailsNamingIt) {
  writeScenario("no_world.yaml", "nothere.obj");
  const ToolRun world = run({"-s", path("no_world.yaml"), "--map", path("maps/robot_1.gmm"), "--at", "1,0,0"});
  EXPECT_EQ(world.status, kExitBadInput);
  EXPECT_NE(world.err.find("nothere.obj"), std::string::npos) << world.err;
  const ToolRun scenario = run({"-s", path("nothere.yaml"), "--map", path("maps/robot_1.gmm"), "--at", "1,0,0"});
  EXPECT_EQ(scenario.status, kExitBadInput);
  EXPECT_NE(scenario.err.find(path("nothere.yaml")), std::string::npos) << scenario.err;
}

TEST_F(MapSafetyTool, ABadCommandLineIsAUsageError) {
  EXPECT_EQ(run({"-s", path("scenario.yaml"), "--map", path("maps/robot_1.gmm")}).status, kExitUsage);  // nothing to measure
  EXPECT_EQ(run({"-s", path("scenario.yaml"), "--map", path("maps/robot_1.gmm"), "--at", "1,0"}).status, kExitUsage);
  EXPECT_EQ(run({"--map", path("maps/robot_1.gmm"), "--at", "1,0,0"}).status, kExitUsage);  // no scenario
}

TEST_F(MapSafetyTool, ReportsTheCoresCountsForASavedMap) {
  const ToolRun r = run({"-s", path("scenario.yaml"), "--map", path("maps/robot_1.gmm"), "--at", "1,0,0", "--list", "3"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  map_safety::MapSafety::Config config;
  config.grid.size_x_cells = config.grid.size_y_cells = config.grid.size_z_cells = 40;
  const map_safety::BoxReport want = map_safety::MapSafety(mesh_, config).measureBox(store_, {1.0, 0.0, 0.0});
  ASSERT_GT(want.counts.colliding_safe_in_solid, 0);
  EXPECT_EQ(j["components"], 2);
  ASSERT_EQ(j["boxes"].size(), 1U);
  EXPECT_EQ(j["boxes"][0]["colliding_safe_cells_listed"].size(), 3U);
  const nlohmann::json& total = j["total"];
  EXPECT_EQ(total["cells_counted"], want.counts.counted);
  EXPECT_EQ(total["safe_cells"], want.counts.safe);
  EXPECT_EQ(total["colliding_safe_cells"], want.counts.colliding_safe);
  EXPECT_EQ(total["colliding_safe_cells_in_a_solid"], want.counts.colliding_safe_in_solid);
  EXPECT_EQ(total["free_cells_in_a_surface"], want.counts.free_in_surface);
  EXPECT_EQ(j["world"]["open_edges"], 0);
  EXPECT_EQ(j["world"]["solid_outside"], false);
}

}  // namespace
}  // namespace murmur

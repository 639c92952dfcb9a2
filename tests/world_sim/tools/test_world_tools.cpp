#include <filesystem>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "world_sim/tools/world_tools.h"

namespace murmur::tools {
namespace {

constexpr double kDepthTolMm = 2.0;
const std::string kData = MURMUR_SOURCE_DIR "/tests/world_sim/scene/data/";

std::filesystem::path tempDir() {
  const auto dir = std::filesystem::temp_directory_path() / ("murmur_world_tools_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(WorldTools, ParsePose) {
  RenderDepthOptions o;
  EXPECT_TRUE(parsePose("1.5,-2,0.8,90", o));
  EXPECT_EQ(o.position_m, Eigen::Vector3d(1.5, -2.0, 0.8));
  EXPECT_EQ(o.yaw_deg, 90.0);
  EXPECT_FALSE(parsePose("1,2,3", o));
  EXPECT_FALSE(parsePose("1,2,x,4", o));
  EXPECT_FALSE(parsePose("1,2,3,4,5", o));
}

TEST(WorldTools, RenderWritesSixteenBitDepthAndPreview) {
  const auto dir = tempDir();
  RenderDepthOptions o;
  o.world = scene::worldConfigFromPath(kData + "worlds/nested.world");
  // From (-1, 2.5, 1) looking +x at box_a, whose -x face is at x = 0.5: centre depth 1.5 m.
  o.position_m = {-1.0, 2.5, 1.0};
  o.camera.width = 41;
  o.camera.height = 31;
  o.camera.mount_position_m.setZero();
  o.out_path = (dir / "depth.png").string();
  std::ostringstream out, err;
  ASSERT_EQ(renderDepthTool(o, out, err), 0) << err.str();
  const cv::Mat depth = cv::imread(o.out_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16UC1);
  ASSERT_EQ(depth.cols, 41);
  EXPECT_NEAR(depth.at<std::uint16_t>(15, 20), 1500.0, kDepthTolMm);
  const cv::Mat preview = cv::imread((dir / "depth_preview.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(preview.type(), CV_8UC3);
  std::filesystem::remove_all(dir);
}

TEST(WorldTools, InfoPrintsCountsAndBounds) {
  WorldInfoOptions o;
  o.world = scene::worldConfigFromPath(kData + "worlds/nested.world");
  o.list_models = true;
  std::ostringstream out, err;
  ASSERT_EQ(worldInfoTool(o, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("models: 4"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("triangles: 38"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("box_a"), std::string::npos);
  EXPECT_NE(out.str().find("warning: model 'ground'"), std::string::npos) << out.str();
}

TEST(WorldTools, TopDownMapsHeights) {
  const auto dir = tempDir();
  TopDownOptions o;
  o.world = scene::worldConfigFromPath(kData + "worlds/nested.world");
  o.resolution_m = 0.1;
  o.out_path = (dir / "map.png").string();
  o.heights_path = (dir / "heights.png").string();
  std::ostringstream out, err;
  ASSERT_EQ(topDownTool(o, out, err), 0) << err.str();
  const cv::Mat heights = cv::imread(o.heights_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(heights.type(), CV_16UC1);
  // World x spans -10 .. 12, y 10 (top row) .. -10; box_a's top (z = 1.25) is above (1, 2.5).
  const int col = static_cast<int>((1.0 + 10.0) / 0.1), row = static_cast<int>((10.0 - 2.5) / 0.1);
  EXPECT_NEAR(heights.at<std::uint16_t>(row, col), 1250.0, kDepthTolMm);
  EXPECT_EQ(cv::imread(o.out_path).type(), CV_8UC3);
  std::filesystem::remove_all(dir);
}

TEST(WorldTools, BadFilesGiveAnErrorNotACrash) {
  std::ostringstream out, err;
  WorldInfoOptions info;
  info.world = scene::worldConfigFromPath(kData + "worlds/missing_mesh.world");
  EXPECT_NE(worldInfoTool(info, out, err), 0);
  EXPECT_NE(err.str().find("absent.dae"), std::string::npos) << err.str();
  info.world = scene::worldConfigFromPath(kData + "worlds/malformed.world");
  EXPECT_NE(worldInfoTool(info, out, err), 0);
  RenderDepthOptions render;
  render.world = scene::worldConfigFromPath(kData + "nowhere.stl");
  EXPECT_NE(renderDepthTool(render, out, err), 0);
  render.world = scene::worldConfigFromPath(kData + "worlds/nested.world");
  render.out_path = "/nonexistent_dir/depth.png";
  EXPECT_NE(renderDepthTool(render, out, err), 0);
  TopDownOptions top;
  top.resolution_m = 0.0;
  EXPECT_NE(topDownTool(top, out, err), 0);
}

}  // namespace
}  // namespace murmur::tools

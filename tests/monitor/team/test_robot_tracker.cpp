#include <gtest/gtest.h>

#include <sstream>

#include "monitor/team/robot_tracker.h"

namespace murmur::monitor {
namespace {

RobotStatus status(int robot, std::uint32_t tick, double x_m) {
  RobotStatus s;
  s.robot = robot;
  s.incarnation = 1;
  s.tick = tick;
  s.stamp_s = 0.1 * tick;
  s.state = "exploring";
  s.p_W = Eigen::Vector3d(x_m, 0.0, 1.0);
  s.novel_points_bytes = 1200ULL * tick;
  s.raw_depth_bytes = 38400ULL * tick;
  return s;
}

TEST(RobotTracker, CsvRowPerStatusWithTheDocumentedHeader) {
  RobotTracker tracker;
  EXPECT_TRUE(tracker.update(status(1, 10, 0.0)));
  EXPECT_TRUE(tracker.update(status(2, 10, 5.0)));
  EXPECT_TRUE(tracker.update(status(1, 20, 1.0)));
  EXPECT_FALSE(tracker.update(status(1, 15, 2.0)));  // late duplicate of an older tick
  std::istringstream csv(tracker.csv());
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header + "\n", RobotTracker::kCsvHeader);
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << line;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(tracker.latest().at(1).tick, 20U);
}

TEST(RobotTracker, TrailSkipsSmallStepsAndIsBounded) {
  RobotTracker tracker(RobotTracker::Config{5, 0.5});
  for (int i = 0; i < 20; ++i) tracker.update(status(1, static_cast<std::uint32_t>(i + 1), 0.25 * i));  // 0.25 m steps
  const auto trail = tracker.trail(1);
  ASSERT_EQ(trail.size(), 5U);  // one point per 0.5 m, the newest 5 kept
  EXPECT_NEAR(trail.back().x(), 4.5, 1e-12);
  EXPECT_TRUE(tracker.trail(7).empty());
}

TEST(RobotTracker, CounterfactualRatesPerSimulatedSecond) {
  RobotTracker tracker;
  tracker.update(status(1, 50, 0.0));  // 5 s: 60000 B of novel points, 1.92 MB of depth
  EXPECT_NEAR(tracker.novelPointsBytesPerSimS(1), 12000.0, 1e-9);
  EXPECT_NEAR(tracker.rawDepthBytesPerSimS(1), 384000.0, 1e-9);
  EXPECT_EQ(tracker.novelPointsBytesPerSimS(3), 0.0);
}

}  // namespace
}  // namespace murmur::monitor

// Convergence of the team map over loopback DDS with real processes in the AWS warehouse
// (issue 5): robots map for a short while, then the run ends and they drain; every robot's
// final map (maps/robot_K.gmm) must be the same store, equal to the union of what each
// created. Also a robot started late and a robot killed with SIGKILL and restarted.

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "tests/integration/launch_runner.h"
#include "tests/integration/team_processes.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_domain.h"

namespace murmur::testing {
namespace {

namespace fs = std::filesystem;

std::string warehouseWorld() { return sharedDataDir() + "/worlds/aws_small_warehouse/worlds/small_warehouse.world"; }

std::vector<std::string> overrides(const TestDomains& domains, double duration_s) {
  return {"dds.sim_domain=" + std::to_string(domains.sim()),
          "dds.team_domain=" + std::to_string(domains.team()),
          "world.path=" + warehouseWorld(),
          "duration_s=" + std::to_string(duration_s),
          "clock.tick_period_s=0.1",
          "clock.max_real_time_factor=1.0",
          "clock.ack_timeout_s=3.0",
          "robot.checkpoint_period_s=1.0",
          // Convergence is about the map: the robots turn on the spot rather than plan.
          "planning.enabled=false"};
}

TEST(TeamConvergence, ThreeRobotsMapTheWarehouseThenAgree) {
  ASSERT_TRUE(fs::exists(warehouseWorld())) << "no AWS warehouse under " << sharedDataDir();
  TestDomains domains;
  const std::string run_dir = freshDir("converge");
  std::vector<std::string> args{"--scenario", MURMUR_SOURCE_DIR "/deploy/scenarios/aws_warehouse.yaml", "--run-dir", run_dir};
  for (const std::string& o : overrides(domains, 4.0)) args.insert(args.end(), {"--set", o});
  args.insert(args.end(), {"--set", "clock.max_real_time_factor=0", "--set", "launch.monitor=false"});
  LaunchRunner launcher(args, run_dir + ".out");
  ASSERT_EQ(launcher.wait(150.0), 0) << "launcher failed, see " << run_dir;
  expectConverged(run_dir, 3, "run folder " + run_dir);
}

TEST(TeamConvergence, ALateRobotAndARestartedRobotConverge) {
  ASSERT_TRUE(fs::exists(warehouseWorld())) << "no AWS warehouse under " << sharedDataDir();
  TestDomains domains;
  const std::string run_dir = freshDir("late-restart");
  TeamProcesses team(MURMUR_SOURCE_DIR "/deploy/scenarios/aws_warehouse.yaml", run_dir, overrides(domains, 14.0));
  team.start("world_sim", "world_sim");
  team.start("robot_1", "robot_agent", {"--id", "1"});
  team.start("robot_2", "robot_agent", {"--id", "2"});
  ASSERT_TRUE(team.waitForLog("world_sim", "robot 2 (incarnation 1) joined", 90.0)) << team.logs();
  // Robot 2 maps and checkpoints for a few seconds, then dies without warning.
  ASSERT_TRUE(team.waitForLog("robot_2", "joined the team clock", 30.0)) << team.logs();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_TRUE(fs::exists(run_dir + "/state/robot_2.ckpt")) << team.logs();
  ASSERT_TRUE(team.signal("robot_2", SIGKILL));
  EXPECT_EQ(team.wait("robot_2", 10.0), -SIGKILL);
  // Robot 3 starts late; robot 2 restarts with the same id.
  team.start("robot_3", "robot_agent", {"--id", "3"});
  team.start("robot_2", "robot_agent", {"--id", "2"});
  EXPECT_TRUE(team.waitForLog("robot_2", "robot 2 incarnation 2", 30.0)) << team.logs();
  EXPECT_TRUE(team.waitForLog("robot_2", "recovered", 5.0)) << "the restart did not use its checkpoint\n" << team.logs();
  EXPECT_EQ(team.wait("world_sim", 120.0), 0) << team.logs();
  for (const char* r : {"robot_1", "robot_2", "robot_3"}) EXPECT_EQ(team.wait(r, 30.0), 0) << r << "\n" << team.logs();
  expectConverged(run_dir, 3, team.logs());
  // No id reused: the restart took incarnation 2 (any new component carries it), and what
  // the first incarnation mapped is all there, recovered or returned.
  std::ifstream counter(run_dir + "/state/robot_2.incarnation");
  int incarnation = 0;
  counter >> incarnation;
  EXPECT_EQ(incarnation, 2);
  const MapDump two = readMapDump(run_dir + "/maps/robot_2.gmm");
  std::size_t first = 0;
  for (const mapping::ComponentId id : two.ids) {
    if (id.robot() != 2) continue;
    EXPECT_LE(id.incarnation(), 2);
    first += id.incarnation() == 1 ? 1 : 0;
  }
  EXPECT_GT(first, 0U) << team.logs();
}

}  // namespace
}  // namespace murmur::testing

// Experiments on the launcher: 2-robot E2 and E4 runs in which each robot's global grid receives
// the teammate's points over TEAM and the monitor counts the point_delta traffic; and the
// quick matrix (deploy/experiments/run_matrix.py, E1 and E2, 2 trials) end to end.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/integration/launch_runner.h"
#include "tests/support/test_domain.h"

namespace murmur::testing {
namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  if (in) text << in.rdbuf();
  return text.str();
}

std::string tail(const std::string& text, std::size_t n = 3000) { return text.size() > n ? text.substr(text.size() - n) : text; }

std::string logsOf(const std::string& run_dir) {
  std::string text;
  for (const char* name : {"world_sim", "robot_1", "robot_2", "monitor"})
    text += "--- " + std::string(name) + " ---\n" + tail(readText(run_dir + "/logs/" + name + ".log")) + "\n";
  return text + "--- launcher ---\n" + tail(readText(run_dir + ".out"));
}

// E2 and E4 both map with the full-data global grid; E4 also plans towards its frontiers.
TEST(ExperimentRuns, TwoRobotsInE2AndE4ShareTheirPointsOverTheTeamDomain) {
  for (const std::string config : {"E2", "E4"}) {
    SCOPED_TRACE(config);
    TestDomains domains;
    const std::string run_dir = freshDir(config == "E2" ? "e2" : "e4");
    LaunchRunner launcher({"--scenario", MURMUR_SOURCE_DIR "/deploy/scenarios/experiment_quick.yaml", "--run-dir", run_dir,
                           "--domain-base", std::to_string(domains.sim()), "--set", "experiment.config=" + config, "--set",
                           "monitor.config_name=" + config, "--set", "duration_s=6.0", "--set", "monitor.dashboard.port=0",
                           "--set", "monitor.dashboard.screenshot=false"},
                          run_dir + ".out");
    ASSERT_EQ(launcher.wait(300.0), 0) << logsOf(run_dir);
    for (int robot : {1, 2}) {
      const nlohmann::json report = readJson(run_dir + "/fulldata/robot_" + std::to_string(robot) + ".json");
      ASSERT_FALSE(report.empty()) << "no full-data report of robot " << robot << "\n" << logsOf(run_dir);
      const std::string teammate = std::to_string(3 - robot);
      EXPECT_GT(report.value("points_shared", 0), 0) << report.dump();
      EXPECT_GT(report["remote_points_by_sender"].value(teammate, 0), 0) << report.dump();
      EXPECT_EQ(report.value("rejected", -1), 0) << report.dump();
      EXPECT_EQ(report.value("unreachable_cells", -1), 0) << report.dump();
      EXPECT_GT(report.value("global_known_cells", 0), 1000) << report.dump();
      const bool e4_said = readText(run_dir + "/logs/robot_" + std::to_string(robot) + ".log")
                               .find("frontiers of the team's map beyond the local grid (E4)") != std::string::npos;
      EXPECT_EQ(e4_said, config == "E4") << "robot " << robot;
    }
    const nlohmann::json summary = readJson(run_dir + "/summary.json");
    const nlohmann::json team = jsonAt(summary, "/traffic/team/payload_bytes_per_s");
    ASSERT_TRUE(team.is_object()) << summary.dump(1);
    EXPECT_GT(team.value("point_delta", 0.0), 0.0) << team.dump();
    EXPECT_EQ(team.value("map_delta", 0.0), 0.0) << team.dump();  // the full-data baselines send no GMM
    EXPECT_EQ(summary.value("config_name", ""), config);
  }
}

TEST(ExperimentRuns, TheQuickMatrixProducesEveryFile) {
  TestDomains domains;
  const std::string out = freshDir("quick-matrix");
  const std::string cmd = "/usr/bin/python3 " MURMUR_SOURCE_DIR "/deploy/experiments/run_matrix.py --scenario " MURMUR_SOURCE_DIR
                          "/deploy/scenarios/experiment_quick.yaml --configs E1,E2 --trials 2 --duration 4 --out " + out +
                          " --launcher " MURMUR_BINARY_DIR "/bin/murmur_launch --domain-base " + std::to_string(domains.sim()) +
                          " > " + out + ".out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << tail(readText(out + ".out"));
  for (const char* config : {"E1", "E2"})
    for (int trial : {1, 2}) {
      const std::string run = out + "/" + config + "/trial_" + std::to_string(trial);
      for (const char* file : {"summary.json", "entropy.csv", "traffic.csv", "robots.csv", "world_sim.json"})
        EXPECT_TRUE(fs::exists(run + "/" + file)) << run << "/" << file;
    }
  for (const char* file : {"results.json", "results.md", "fig6_entropy.png", "fig7_traffic.png"})
    EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  const nlohmann::json results = readJson(out + "/results.json");
  EXPECT_GT(results.value("reference_reduction_bits", 0.0), 0.0);
  for (const char* config : {"E1", "E2"}) {
    EXPECT_EQ(results["runs"][config].value("trials", 0), 2) << config;
    EXPECT_EQ(results["runs"][config].value("collisions_total", -1), 0) << config;
    const double final_percent = results["table_one"][config].value("final_percent", -1.0);
    EXPECT_GT(final_percent, 0.0) << config;
    EXPECT_LE(final_percent, 100.0 + 1e-9) << config;
  }
  EXPECT_GT(results["traffic"]["E1"]["mean_bytes_per_s_per_robot"].value("map_delta", 0.0), 0.0);
  EXPECT_GT(results["traffic"]["E2"]["mean_bytes_per_s_per_robot"].value("point_delta", 0.0), 0.0);
  // Resumable: a second call finds every run finished and only aggregates.
  const std::string again = "/usr/bin/python3 " MURMUR_SOURCE_DIR "/deploy/experiments/run_matrix.py --scenario " MURMUR_SOURCE_DIR
                            "/deploy/scenarios/experiment_quick.yaml --configs E1,E2 --trials 2 --duration 4 --out " + out +
                            " --launcher " MURMUR_BINARY_DIR "/bin/murmur_launch > " + out + ".again 2>&1";
  ASSERT_EQ(std::system(again.c_str()), 0) << tail(readText(out + ".again"));
  EXPECT_NE(readText(out + ".again").find("4 finished, 0 to run"), std::string::npos) << readText(out + ".again");
}

}  // namespace
}  // namespace murmur::testing

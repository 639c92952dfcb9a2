// The deployed configuration runs secured (issue #9): a launcher run in network-namespace mode
// makes the team's PKI in the run folder, every process joins TEAM with DDS-Security, and the
// team still shares its maps (every robot holds its teammates' components, digests equal, the
// monitor hears every robot). Skips with the reason when namespaces are unavailable.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "deploy/netns/netns_host.h"
#include "tests/integration/launch_runner.h"
#include "tests/network/netns_probe.h"
#include "tests/support/test_domain.h"

namespace murmur::testing {
namespace {

constexpr double kRunS = 8.0;
constexpr double kLaunchTimeoutS = 180.0;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(NetnsSecure, ANamespaceRunIsSecuredByDefaultAndTheTeamConverges) {
  if (const auto reason = netnsUnavailable()) GTEST_SKIP() << "network namespaces unavailable: " << *reason;
  TestDomains domains;
  const std::string run_dir = freshDir("netns_secure");
  const std::string prefix = testPrefix() + "s";
  LaunchRunner launcher({"--scenario", std::string(MURMUR_SOURCE_DIR) + "/deploy/scenarios/netns_lossy.yaml", "--run-dir", run_dir,
                         "--domain-base", std::to_string(domains.sim()), "--set", "duration_s=" + std::to_string(kRunS), "--set",
                         "launch.network.prefix=" + prefix, "--set", "planning.enabled=false", "--set", "launch.network.link.loss_percent=0",
                         "--set", "launch.network.link.delay_ms=5", "--set", "launch.network.link.jitter_ms=0",
                         // At most real time: the 8 s run leaves time for discovery and the
                         // handshakes even when a first announcement is lost on a loaded machine.
                         "--set", "clock.max_real_time_factor=1.0",
                         // A handshake that had to be retried can still complete after the final
                         // tick: the drain waits for it (it ends as soon as the team agrees).
                         "--set", "robot.drain_timeout_s=20"},
                        run_dir + ".out");
  const int status = launcher.wait(kLaunchTimeoutS);
  const std::string out = readText(run_dir + ".out");
  ASSERT_EQ(status, 0) << out << readText(run_dir + "/logs/robot_1.log");
  for (const std::string& ns : netns::listNamespaces()) EXPECT_NE(ns.rfind(prefix + "-", 0), 0u) << ns << " left behind";

  // Secured: the launcher made the PKI in the run folder and said so.
  EXPECT_NE(out.find("TEAM secured with DDS-Security, PKI in " + run_dir + "/pki"), std::string::npos) << out;
  for (const std::string member : {"robot_1", "robot_2", "robot_3", "monitor"}) {
    struct stat st {};
    ASSERT_EQ(stat((run_dir + "/pki/members/" + member + "/key.pem").c_str(), &st), 0) << member;
    EXPECT_EQ(st.st_mode & 0777, 0600U) << member;
  }
  const std::string robot_log = readText(run_dir + "/logs/robot_1.log");
  EXPECT_NE(robot_log.find("security:\n    enabled: true"), std::string::npos) << "robot_1's effective config is not secured";
  EXPECT_EQ(robot_log.find("refused TEAM participant"), std::string::npos) << "a team member was refused:\n" << robot_log;

  // The team worked through DDS-Security: the monitor (a secured subscriber) heard every robot
  // and every robot holds exactly the union of what the three created.
  const nlohmann::json summary = readJson(run_dir + "/summary.json");
  std::vector<nlohmann::json> last(4);
  std::int64_t created = 0;
  for (int robot = 1; robot <= 3; ++robot) {
    last[robot] = jsonAt(summary, "/monitor/robots/" + std::to_string(robot) + "/last_telemetry");
    ASSERT_TRUE(last[robot].is_object()) << "the monitor holds no telemetry from robot " << robot << "\n"
                                         << out << readText(run_dir + "/logs/monitor.log");
    created += last[robot].value("own_components", std::int64_t{0});
  }
  for (int robot = 1; robot <= 3; ++robot) {
    const std::int64_t components = last[robot].value("components", std::int64_t{0});
    EXPECT_GT(components, last[robot].value("own_components", std::int64_t{0})) << "robot " << robot;
    EXPECT_EQ(components, created) << "robot " << robot;
    EXPECT_EQ(last[robot]["map_digest"], last[1]["map_digest"]) << "robot " << robot;
  }
  RecordProperty("components_created", std::to_string(created));
}

}  // namespace
}  // namespace murmur::testing

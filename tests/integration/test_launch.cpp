#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "tests/integration/launch_runner.h"
#include "tests/support/mcap_reference.h"
#include "tests/support/test_domain.h"

namespace murmur::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> baseArgs(const std::string& run_dir, const TestDomains& domains) {
  return {"--scenario", MURMUR_SOURCE_DIR "/deploy/scenarios/default.yaml",
          "--run-dir", run_dir,
          "--domain-base", std::to_string(domains.sim()),
          "--set", "team.robots=2",
          "--set", "duration_s=5.0",
          "--set", "clock.tick_period_s=0.1",
          // These tests are about the lockstep and the launcher: robots map but do not fly.
          "--set", "planning.enabled=false"};
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  if (in) text << in.rdbuf();
  return text.str();
}

/// The tail of every process log of a run, for failure messages.
std::string logsOf(const std::string& run_dir) {
  std::string text;
  for (const char* name : {"world_sim", "robot_1", "robot_2", "monitor"}) {
    const std::string all = readText(run_dir + "/logs/" + name + ".log");
    text += "--- " + std::string(name) + " ---\n" + (all.size() > 3000 ? all.substr(all.size() - 3000) : all) + "\n";
  }
  const std::string launcher = readText(run_dir + ".out");
  return text + "--- launcher ---\n" + (launcher.size() > 3000 ? launcher.substr(launcher.size() - 3000) : launcher);
}

const nlohmann::json* robotRecord(const nlohmann::json& world, int robot) {
  for (const auto& r : world["robots"])
    if (r["robot"] == robot) return &r;
  return nullptr;
}

/// run.mcap, read by the format's reference reader: every TEAM sample the monitor counted, under
/// its topic, decodes by its IDL schema; each telemetry sample decodes to the position the
/// monitor read from it (the robot's pose message stamped with the sample's time).
void expectRecordingOfWhatTheMonitorHeard(const std::string& run_dir, const nlohmann::json& summary) {
  ASSERT_TRUE(fs::exists(run_dir + "/run.mcap"));
  const nlohmann::json r = readMcapWithReference(run_dir + "/run.mcap");
  ASSERT_FALSE(r.is_null());
  std::map<int, std::string> topic_of;
  for (const nlohmann::json& c : r["channels"]) topic_of[c["id"].get<int>()] = c["topic"].get<std::string>();
  std::map<std::string, int> counts;
  std::map<std::string, nlohmann::json> poses;  // "robot/log time" -> translation
  for (const nlohmann::json& m : r["messages"]) {
    const std::string& topic = topic_of[m["channel"].get<int>()];
    ++counts[topic];
    ASSERT_FALSE(m["decoded"].is_null()) << topic;
    if (topic.rfind("/robots/robot_", 0) == 0)
      poses[topic.substr(14, topic.find('/', 14) - 14) + "/" + m["logTime"].get<std::string>()] = m["decoded"]["translation"];
  }
  for (const char* topic : {"map_delta", "view_delta", "point_delta", "telemetry"}) {
    const nlohmann::json heard = jsonAt(summary, std::string("/monitor/topics/") + topic + "/samples");
    EXPECT_EQ(counts["murmur/team/" + std::string(topic)], heard.is_number() ? heard.get<int>() : 0) << topic;
  }
  EXPECT_GT(counts["murmur/team/map_delta"], 0);
  // The surface components as ellipsoids: some, never more than the monitor decoded.
  std::size_t spheres = 0;
  for (const nlohmann::json& m : r["messages"])
    if (topic_of[m["channel"].get<int>()] == "/map/components")
      for (const nlohmann::json& e : m["decoded"]["entities"]) spheres += e["spheres"].size();
  EXPECT_GT(spheres, 0U);
  EXPECT_LE(spheres, jsonAt(summary, "/monitor/summary/components/overheard").get<std::size_t>());
  int matched = 0;
  for (const nlohmann::json& m : r["messages"]) {
    if (topic_of[m["channel"].get<int>()] != "murmur/team/telemetry") continue;
    const nlohmann::json& t = m["decoded"];
    EXPECT_TRUE(t["robot"] == 1 || t["robot"] == 2) << t.dump();
    const auto pose = poses.find(std::to_string(t["robot"].get<int>()) + "/" + t["stamp_ns"].get<std::string>());
    if (pose == poses.end()) continue;
    ++matched;
    EXPECT_NEAR(pose->second["x"].get<double>(), t["x_m"].get<double>(), 1e-3);
    EXPECT_NEAR(pose->second["z"].get<double>(), t["z_m"].get<double>(), 1e-3);
  }
  EXPECT_EQ(matched, counts["murmur/team/telemetry"]);
}

TEST(Launch, TwoRobotsRunFiftyLockstepTicks) {
  TestDomains domains;
  const std::string run_dir = freshDir("lockstep");
  std::vector<std::string> args = baseArgs(run_dir, domains);
  args.insert(args.end(), {"--set", "clock.max_real_time_factor=0"});
  LaunchRunner launcher(args, run_dir + ".out");
  ASSERT_EQ(launcher.wait(120.0), 0) << logsOf(run_dir);

  const nlohmann::json summary = readJson(run_dir + "/summary.json");
  ASSERT_FALSE(summary.empty()) << "no summary.json in " << run_dir;
  ASSERT_TRUE(summary["world_sim"].is_object()) << logsOf(run_dir);
  ASSERT_TRUE(summary["monitor"].is_object()) << logsOf(run_dir);
  EXPECT_TRUE(fs::exists(run_dir + "/scenario.yaml"));
  for (const char* log : {"world_sim", "robot_1", "robot_2", "monitor"})
    EXPECT_TRUE(fs::exists(run_dir + "/logs/" + log + ".log")) << log;
  EXPECT_TRUE(fs::exists(run_dir + "/traffic.csv"));
  EXPECT_TRUE(fs::exists(run_dir + "/entropy.csv"));
  EXPECT_TRUE(fs::exists(run_dir + "/evaluation_grid.bt"));
  expectRecordingOfWhatTheMonitorHeard(run_dir, summary);
  // The independent evaluation saw the robots' frames.
  EXPECT_GT(jsonAt(summary, "/monitor/exploration/final_reduction_bits").get<double>(), 0.0) << logsOf(run_dir);

  // Every process's CPU time, from wait4: spent (> 0) and within what the machine's cores give.
  const double cores = std::max(1U, std::thread::hardware_concurrency());
  for (const nlohmann::json& p : summary["processes"]) {
    ASSERT_TRUE(p["cpu_s"].is_number()) << p.dump();
    EXPECT_GT(p["cpu_s"].get<double>(), 0.0) << p.dump();
    EXPECT_LE(p["cpu_s"].get<double>(), cores * summary["wall_s"].get<double>()) << p.dump();
  }

  const nlohmann::json& world = summary["world_sim"];
  EXPECT_EQ(world["outcome"], "completed");
  EXPECT_EQ(world["ticks_done"], 50);
  // One listed event per counted contact.
  ASSERT_TRUE(summary["collision_events"].is_array());
  EXPECT_EQ(summary["collision_events"].size(), summary["collisions"].get<std::size_t>());
  for (int robot : {1, 2}) {
    const nlohmann::json* r = robotRecord(world, robot);
    ASSERT_NE(r, nullptr) << "robot " << robot << " never joined";
    EXPECT_EQ((*r)["acked_ticks"], 50) << "robot " << robot;
    EXPECT_EQ((*r)["last_acked_tick"], 50) << "robot " << robot;
    EXPECT_EQ((*r)["out_of_order_acks"], 0) << "robot " << robot;
    EXPECT_EQ((*r)["joined_tick"], 1) << "robot " << robot;
    const nlohmann::json telemetry = jsonAt(summary, "/monitor/robots/" + std::to_string(robot) + "/topics/telemetry");
    ASSERT_TRUE(telemetry.is_object()) << "the monitor heard no telemetry from robot " << robot << logsOf(run_dir);
    // One telemetry sample per simulated second plus the final one; best effort on
    // loopback may drop one.
    EXPECT_GE(telemetry["samples"].get<int>(), 4) << "robot " << robot;
    EXPECT_GT(telemetry["payload_bytes"].get<int>(), 0);
    // Each robot mapped its frames, shared its components and dumped its map at exit.
    const nlohmann::json last = jsonAt(summary, "/monitor/robots/" + std::to_string(robot) + "/last_telemetry");
    ASSERT_TRUE(last.is_object()) << "the monitor holds no telemetry from robot " << robot << logsOf(run_dir);
    EXPECT_GT(last["own_components"].get<int>(), 0) << "robot " << robot;
    EXPECT_GT(last["components"].get<int>(), last["own_components"].get<int>()) << "robot " << robot << " has teammates' components";
    EXPECT_TRUE(fs::exists(run_dir + "/maps/robot_" + std::to_string(robot) + ".gmm"));
    EXPECT_TRUE(fs::exists(run_dir + "/maps/robot_" + std::to_string(robot) + ".ply"));
  }
}

TEST(Launch, AKilledRobotIsDeclaredDeadAndTheOtherFinishes) {
  TestDomains domains;
  const std::string run_dir = freshDir("kill");
  std::vector<std::string> args = baseArgs(run_dir, domains);
  // Paced at real time so that the kill lands mid-run; a short ack timeout.
  args.insert(args.end(), {"--set", "clock.max_real_time_factor=1.0", "--set", "clock.ack_timeout_s=2.0"});
  LaunchRunner launcher(args, run_dir + ".out");

  // Wait until world_sim has robot 2 in its lockstep (the machine may be slow to start the
  // processes), let a second of ticks pass, then kill robot 2 with SIGKILL.
  nlohmann::json pids;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (std::chrono::steady_clock::now() < deadline &&
         readText(run_dir + "/logs/world_sim.log").find("robot 2 (incarnation 1) joined") == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  pids = readJson(run_dir + "/processes.json");
  ASSERT_TRUE(pids.contains("robot_2")) << "the launcher never started the robots\n" << logsOf(run_dir);
  ASSERT_NE(readText(run_dir + "/logs/world_sim.log").find("robot 2 (incarnation 1) joined"), std::string::npos)
      << "robot 2 never joined\n" << logsOf(run_dir);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ASSERT_EQ(kill(pids["robot_2"].get<int>(), SIGKILL), 0);

  const int status = launcher.wait(120.0);
  EXPECT_EQ(status, 2) << "the launcher's exit status must report the dead robot\n" << logsOf(run_dir);
  const nlohmann::json summary = readJson(run_dir + "/summary.json");
  ASSERT_FALSE(summary.empty());
  ASSERT_TRUE(summary["world_sim"].is_object()) << logsOf(run_dir);
  ASSERT_EQ(summary["deaths"].size(), 1U);
  EXPECT_EQ(summary["deaths"][0]["process"], "robot_2");
  EXPECT_EQ(summary["deaths"][0]["signal"], SIGKILL);

  // Every process's CPU time, from wait4: spent (> 0) and within what the machine's cores give.
  const double cores = std::max(1U, std::thread::hardware_concurrency());
  for (const nlohmann::json& p : summary["processes"]) {
    ASSERT_TRUE(p["cpu_s"].is_number()) << p.dump();
    EXPECT_GT(p["cpu_s"].get<double>(), 0.0) << p.dump();
    EXPECT_LE(p["cpu_s"].get<double>(), cores * summary["wall_s"].get<double>()) << p.dump();
  }

  const nlohmann::json& world = summary["world_sim"];
  EXPECT_EQ(world["outcome"], "completed");
  EXPECT_EQ(world["ticks_done"], 50);
  // One listed event per counted contact.
  ASSERT_TRUE(summary["collision_events"].is_array());
  EXPECT_EQ(summary["collision_events"].size(), summary["collisions"].get<std::size_t>());
  const nlohmann::json* dead = robotRecord(world, 2);
  ASSERT_NE(dead, nullptr);
  EXPECT_EQ((*dead)["state"], "dead");
  ASSERT_FALSE((*dead)["dead_at_tick"].is_null());
  // Declared dead at the first tick it failed to ack, i.e. within one timeout.
  EXPECT_EQ((*dead)["dead_at_tick"].get<int>(), (*dead)["last_acked_tick"].get<int>() + 1);
  EXPECT_LT((*dead)["last_acked_tick"].get<int>(), 50);
  const nlohmann::json* alive = robotRecord(world, 1);
  ASSERT_NE(alive, nullptr);
  EXPECT_EQ((*alive)["acked_ticks"], 50);
  EXPECT_EQ((*alive)["state"], "live");
}

}  // namespace
}  // namespace murmur::testing

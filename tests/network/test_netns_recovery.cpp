// Late join and crash recovery over the impaired namespace links (issue 5): processes are
// started one by one inside their namespaces (not through the launcher), so that a robot can
// start late and another can be killed with SIGKILL and restarted in its own namespace.

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "deploy/netns/command_runner.h"
#include "deploy/netns/netns_host.h"
#include "robot_agent/sharing/store_checkpoint.h"
#include "tests/integration/launch_runner.h"
#include "tests/integration/team_processes.h"
#include "tests/network/netns_probe.h"
#include "tests/support/test_domain.h"

namespace murmur::testing {
namespace {

namespace fs = std::filesystem;

const std::string kDelayer = std::string(MURMUR_BINARY_DIR) + "/bin/murmur_link_delayer";
constexpr int kRobots = 3;

std::string yamlList(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out + "]";
}

/// `ip netns exec <ns>` for robot `robot` (0: the host namespace of world_sim).
std::vector<std::string> inNamespace(const netns::Topology& t, int robot) {
  return {netns::findExecutable("ip"), "netns", "exec", robot == 0 ? t.hostNamespace() : t.robotNamespace(robot)};
}

/// The DDS addresses of a process in robot `robot`'s namespace, as the launcher sets them
/// (deploy/launcher/netns_session.cpp, NetnsSession::place).
std::vector<std::string> ddsPlacement(const netns::Topology& t, const netns::EmulationConfig& e, int robot) {
  using netns::Topology;
  const std::string sim = robot == 0 ? Topology::hostSimAddress() : Topology::robotSimAddress(robot);
  const std::string team = robot == 0 ? Topology::hostTeamAddress() : Topology::robotTeamAddress(robot);
  const std::vector<std::string> sim_peers = robot == 0 ? t.simAddresses() : std::vector<std::string>{Topology::hostSimAddress()};
  std::vector<std::string> args;
  for (const std::string& o : {"dds.sim.interfaces=[" + sim + "]", "dds.sim.initial_peers=" + yamlList(sim_peers),
                               "dds.team.interfaces=[" + team + "]", "dds.team.initial_peers=" + yamlList(e.team_initial_peers ? t.teamAddresses() : std::vector<std::string>{}),
                               "dds.max_participants_per_host=" + std::to_string(e.participants_per_namespace),
                               "dds.team.data_multicast=" + e.team_data_multicast})
    args.insert(args.end(), {"--set", o});
  return args;
}

/// The robot's checkpoint, or nullopt while it is missing or unreadable.
std::optional<sharing::Checkpoint> readCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream bytes;
  bytes << in.rdbuf();
  sharing::StoreCheckpoint::Decoded d = sharing::StoreCheckpoint::decode(bytes.str());
  if (d.status != sharing::StoreCheckpoint::Status::kOk) return std::nullopt;
  return std::move(d.checkpoint);
}

/// Waits until `path` holds a checkpoint of at least `stamp_s` simulated seconds.
std::optional<sharing::Checkpoint> waitForCheckpoint(const std::string& path, double stamp_s, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto cp = readCheckpoint(path); cp && static_cast<double>(cp->stamp_ns) * 1e-9 >= stamp_s) return cp;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return std::nullopt;
}

/// The tick at which a robot's log says it joined the team clock (its last start), or -1.
long joinedTick(const std::string& log) {
  static const std::regex kJoined("joined the team clock at tick ([0-9]+)");
  long tick = -1;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), kJoined); it != std::sregex_iterator(); ++it)
    tick = std::stol((*it)[1].str());
  return tick;
}

// A robot started 60 simulated seconds late and a robot killed with SIGKILL and restarted in
// its namespace, both on 10 % loss and 50 +- 5 ms delay. The lockstep clock runs as fast as
// the machine allows: what a late joiner must catch up with is the map the team built and
// writers whose history has long moved on, which 60 simulated seconds give exactly as 60
// wall seconds would (DDS leases and heartbeats are wall-clock, and settle within 2 s).
TEST(NetnsRecovery, ALateRobotAndARestartedRobotConvergeUnderLoss) {
  if (const auto reason = netnsUnavailable()) GTEST_SKIP() << "network namespaces unavailable: " << *reason;
  constexpr double kLateS = 60.0;      // robot 3 starts once the team clock passed this
  constexpr double kDurationS = 75.0;  // simulated run length: 15 s after the late join
  constexpr double kTick = 0.1;
  TestDomains domains;
  const std::string run_dir = freshDir("recovery");

  netns::EmulationConfig emulation;
  emulation.mode = netns::NetworkMode::kNetns;
  emulation.link.loss_percent = 10.0;
  emulation.link.delay_ms = 50.0;
  emulation.link.jitter_ms = 5.0;
  const std::string prefix = testPrefix() + "r";
  {
    // Declared before the processes: they are killed before the namespaces go, also when an
    // assertion ends the test early.
    netns::NetnsHost host(netns::Topology(prefix, kRobots), emulation, kDelayer);
    ASSERT_NO_THROW(host.up());
    const netns::Topology& t = host.topology();
    TeamProcesses team(MURMUR_SOURCE_DIR "/deploy/scenarios/netns_lossy.yaml", run_dir,
                       {"dds.sim_domain=" + std::to_string(domains.sim()), "dds.team_domain=" + std::to_string(domains.team()),
                        "duration_s=" + std::to_string(kDurationS), "clock.tick_period_s=" + std::to_string(kTick),
                        "clock.max_real_time_factor=0", "clock.ack_timeout_s=10.0", "clock.startup_timeout_s=5.0",
                        "robot.checkpoint_period_s=1.0", "robot.digest_trace=true",
                        "planning.enabled=false"});
    auto startRobot = [&](int robot, std::vector<std::string> extra = {}) {
      extra.insert(extra.end(), {"--id", std::to_string(robot)});
      const std::vector<std::string> dds = ddsPlacement(t, emulation, robot);
      extra.insert(extra.end(), dds.begin(), dds.end());
      team.start("robot_" + std::to_string(robot), "robot_agent", extra, inNamespace(t, robot));
    };
    team.start("world_sim", "world_sim", ddsPlacement(t, emulation, 0), inNamespace(t, 0));
    startRobot(1);
    startRobot(2);

    // Robots 1 and 2 map for 60 simulated seconds (robot 1's checkpoint stamp tells the clock).
    const std::string ckpt2 = run_dir + "/state/robot_2.ckpt";
    ASSERT_TRUE(waitForCheckpoint(run_dir + "/state/robot_1.ckpt", kLateS, 150.0)) << team.logs();
    // Robot 2 dies without warning, after at least one checkpoint; then robot 3 starts late
    // and robot 2 restarts with the same id in its own namespace.
    ASSERT_TRUE(team.signal("robot_2", SIGKILL));
    EXPECT_EQ(team.wait("robot_2", 10.0), -SIGKILL);
    const std::optional<sharing::Checkpoint> before = readCheckpoint(ckpt2);
    ASSERT_TRUE(before) << "robot 2 left no readable checkpoint\n" << team.logs();
    EXPECT_EQ(before->incarnation, 1);
    // Robot 2 restarts at once, while world_sim still lists its dead incarnation (it waits
    // clock.ack_timeout_s for it): the restart must not take that listing for its own. Its
    // first hello is lost: written before discovery matched world_sim's reader, which happened
    // by itself in about half the runs; what robot 2 sends on SIM is dropped for its first
    // second to make it certain, and hellos while no tick arrived are 4 s apart, so that the
    // listing arrives before another hello.
    const auto holdSim = [&](bool hold) {
      const std::string nft = netns::findExecutable("nft");
      const std::vector<std::string> in{netns::findExecutable("ip"), "netns", "exec", t.robotNamespace(2), nft};
      if (!hold) return netns::runCommand({in[0], in[1], in[2], in[3], in[4], "delete", "table", "inet", "murmur_hold"});
      return netns::runCommand({in[0], in[1], in[2], in[3], in[4], "-f", "-"},
                               "table inet murmur_hold {\n chain out {\n type filter hook output priority 0;\n"
                               " oifname \"sim0\" drop\n }\n}\n");
    };
    const netns::CommandResult holding = holdSim(true);
    ASSERT_TRUE(holding.ok()) << holding.output;
    startRobot(2, {"--set", "robot.hello_period_s=4"});
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const netns::CommandResult released = holdSim(false);
    ASSERT_TRUE(released.ok()) << released.output;
    startRobot(3);
    EXPECT_TRUE(team.waitForLog("robot_2", "robot 2 incarnation 2", 30.0)) << team.logs();
    // It joins through its own hello, taken while world_sim still waits for the dead
    // incarnation: that incarnation is replaced, never declared dead (a restart that took the
    // listing for its own said no hello, and world_sim waited out the 10 s ack timeout).
    EXPECT_TRUE(team.waitForLog("world_sim", "robot 2 (incarnation 2) joined", 30.0)) << team.logs();
    EXPECT_EQ(team.log("world_sim").find("robot 2 (incarnation 1) declared dead"), std::string::npos)
        << "the restart joined only after world_sim gave up on its predecessor\n" << team.logs();
    EXPECT_TRUE(team.waitForLog("robot_2", "recovered", 10.0)) << "the restart did not use its checkpoint\n" << team.logs();
    EXPECT_EQ(team.wait("world_sim", 150.0), 0) << team.logs();
    for (const char* r : {"robot_1", "robot_2", "robot_3"}) EXPECT_EQ(team.wait(r, 30.0), 0) << r << "\n" << team.logs();

    // Robot 3 really was late: it joined the clock after 60 simulated seconds.
    EXPECT_GE(joinedTick(team.log("robot_3")), static_cast<long>(kLateS / kTick)) << team.logs();
    RecordProperty("robot_3_joined_tick", std::to_string(joinedTick(team.log("robot_3"))));
    RecordProperty("robot_2_checkpoint_s", std::to_string(static_cast<double>(before->stamp_ns) * 1e-9));

    // Converged: all three stores are the union of what each robot holds of its own.
    expectConverged(run_dir, kRobots, team.logs());

    // No id reused: the restart took incarnation 2, and every component robot 2's first
    // incarnation checkpointed is in the final maps with the same parameters (an id given to
    // a second component would change them, or the digests would disagree).
    std::ifstream counter(run_dir + "/state/robot_2.incarnation");
    int incarnation = 0;
    counter >> incarnation;
    EXPECT_EQ(incarnation, 2);
    for (int r = 1; r <= kRobots; ++r) {
      const MapDump dump = readMapDump(run_dir + "/maps/robot_" + std::to_string(r) + ".gmm");
      ASSERT_TRUE(dump.ok) << dump.message;
      std::size_t checked = 0;
      for (const mapping::GaussianComponent& c : before->components) {
        if (c.id.robot() != 2) continue;
        const auto it = std::lower_bound(dump.ids.begin(), dump.ids.end(), c.id);
        ASSERT_TRUE(it != dump.ids.end() && *it == c.id) << "robot " << r << " lacks " << c.id.value;
        const mapping::GaussianComponent& held = dump.components[static_cast<std::size_t>(it - dump.ids.begin())];
        EXPECT_EQ(held.mean_W, c.mean_W) << "robot " << r << ", id " << c.id.value;
        EXPECT_EQ(held.covariance, c.covariance) << "robot " << r << ", id " << c.id.value;
        ++checked;
      }
      EXPECT_GT(checked, 0U);
      for (const mapping::ComponentId id : dump.ids) {
        if (id.robot() == 2) {
          EXPECT_LE(id.incarnation(), 2) << "robot " << r;
        }
      }
    }
  }
  for (const std::string& ns : netns::listNamespaces()) EXPECT_NE(ns.rfind(prefix + "-", 0), 0u) << ns << " left behind";
}

}  // namespace
}  // namespace murmur::testing

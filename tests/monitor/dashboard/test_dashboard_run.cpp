// The dashboard of a real (short) run: the launcher runs world_sim, two robots and the monitor
// with the dashboard on; after the run's outputs are written the monitor keeps serving its final
// state (monitor.dashboard.linger_s). The test checks that /api/state's numbers are those of the
// CSVs in the run folder, that headless Chromium draws the page with data, and that the monitor
// saved its screenshot in the run folder.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "monitor/dashboard/headless_browser.h"
#include "tests/support/test_domain.h"

#include <httplib.h>  // after Eigen (see test_dashboard_server.cpp)

namespace murmur::monitor {
namespace {

namespace fs = std::filesystem;

constexpr double kOutputsTimeoutS = 120.0;   // run + evaluation + screenshot on a loaded machine
constexpr double kLingerS = 40.0;            // the monitor serves its final state this long (SIGTERM ends it sooner)
constexpr double kEntropyTolBits = 0.01;     // entropy.csv has 3 decimals
constexpr double kFractionTol = 1e-6;        // coverage.csv: 6 decimals
constexpr double kVolumeTolM3 = 1e-3;        // and volumes to 3
constexpr int kScriptTimeMs = 3000;
constexpr double kBrowserTimeoutS = 60.0;

using Csv = std::vector<std::map<std::string, std::string>>;

Csv readCsv(const std::string& path) {
  std::ifstream in(path);
  Csv rows;
  std::string line;
  if (!std::getline(in, line)) return rows;
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string v; std::getline(ls, v, ',') && i < header.size(); ++i) row[header[i]] = v;
    rows.push_back(row);
  }
  return rows;
}

/// A port free right now (bound to 0 and released; the monitor binds it a moment later).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 && ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0)
    port = ntohs(addr.sin_port);
  ::close(fd);
  return port;
}

std::string attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (std::regex_search(dom, m, std::regex(name + "=\"([^\"]*)\""))) return m[1];
  return "";
}

class Launch {
 public:
  Launch(const std::vector<std::string>& args, const std::string& out_path) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const int fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Launch() {
    if (pid_ > 0 && !reaped_) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  /// Ends the monitor's lingering (SIGTERM to it alone: it exits cleanly) and waits for the
  /// launcher; returns its exit status, or -1 if it was killed.
  int finish(const std::string& run_dir) {
    std::ifstream in(run_dir + "/processes.json");
    const nlohmann::json pids = nlohmann::json::parse(in, nullptr, false);
    if (pids.is_object() && pids.contains("monitor")) ::kill(pids["monitor"].get<pid_t>(), SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

TEST(DashboardRun, TheStateMatchesTheCsvsAndChromiumDrawsIt) {
  testing::TestDomains domains;
  const std::string run_dir = std::string(MURMUR_BINARY_DIR) + "/Testing/runs/dashboard-" + std::to_string(::getpid());
  fs::remove_all(run_dir);
  fs::create_directories(fs::path(run_dir).parent_path());
  const int port = freePort();
  ASSERT_GT(port, 0);
  const bool chromium = HeadlessBrowser::find().has_value();
  Launch launch({std::string(MURMUR_BINARY_DIR) + "/bin/murmur_launch", "--scenario", MURMUR_SOURCE_DIR "/deploy/scenarios/default.yaml",
                 "--run-dir", run_dir, "--domain-base", std::to_string(domains.sim()),
                 "--set", "team.robots=2", "--set", "duration_s=6.0", "--set", "clock.tick_period_s=0.1",
                 "--set", "clock.max_real_time_factor=0", "--set", "monitor.plots=false",
                 "--set", "monitor.dashboard.port=" + std::to_string(port),
                 "--set", "monitor.dashboard.linger_s=" + std::to_string(kLingerS),
                 "--set", "launch.grace_s=" + std::to_string(kLingerS + 20.0)},
                run_dir + ".out");

  // The monitor writes monitor.json, the CSVs and then its screenshot before it lingers.
  const std::string done_marker = chromium ? run_dir + "/dashboard.png" : run_dir + "/robots.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kOutputsTimeoutS);
  while (!fs::exists(done_marker) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(fs::exists(done_marker)) << "no " << done_marker << " within " << kOutputsTimeoutS << " s";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the PNG written to its end

  httplib::Client client("127.0.0.1", port);
  const auto res = client.Get("/api/state");
  ASSERT_TRUE(res) << "dashboard not reachable on port " << port;
  const nlohmann::json state = nlohmann::json::parse(res->body);
  ASSERT_TRUE(state["final"].get<bool>()) << "not the final state";

  // traffic.csv: the last row of each (robot, kind) holds the cumulative payload the state shows.
  std::map<std::pair<int, std::string>, std::uint64_t> csv_payload;
  for (const auto& row : readCsv(run_dir + "/traffic.csv"))
    csv_payload[{std::stoi(row.at("robot")), row.at("topic")}] = std::stoull(row.at("payload_bytes"));
  int compared = 0;
  for (const nlohmann::json& r : state["robots"]) {
    const int robot = r["robot"].get<int>();
    for (const auto& [kind, bytes] : r["payload_bytes"].items()) {
      auto it = csv_payload.find({robot, kind});
      const std::uint64_t expected = it == csv_payload.end() ? 0 : it->second;
      EXPECT_EQ(bytes.get<std::uint64_t>(), expected) << "robot " << robot << " " << kind;
      compared += expected > 0 ? 1 : 0;
    }
  }
  EXPECT_GE(compared, 2) << "no traffic to compare";
  // Map deltas are split into their two kinds, which add up to the whole (docs/monitor.md).
  for (int robot : {1, 2}) {
    const std::uint64_t map = csv_payload[{robot, "map_delta"}];
    const std::uint64_t components = csv_payload[{robot, "components"}];
    const std::uint64_t supports = csv_payload[{robot, "supports"}];
    EXPECT_GT(map, 0U) << "robot " << robot << " sent no map delta";
    EXPECT_GT(components, 0U) << "robot " << robot;
    EXPECT_EQ(components + supports, map) << "robot " << robot;
  }
  // entropy.csv: its last row is the state's reduction.
  const Csv entropy = readCsv(run_dir + "/entropy.csv");
  ASSERT_FALSE(entropy.empty());
  EXPECT_NEAR(state["entropy"]["reduction_bits"].get<double>(), std::stod(entropy.back().at("entropy_reduction_bits")), kEntropyTolBits);
  EXPECT_GT(state["entropy"]["reduction_bits"].get<double>(), 0.0);
  // coverage.csv: its last row is the state's coverage of the reachable volume, and the summary's.
  const Csv coverage = readCsv(run_dir + "/coverage.csv");
  ASSERT_FALSE(coverage.empty()) << "no coverage samples: the reachable volume was not computed";
  EXPECT_NEAR(state["coverage"]["reachable_fraction"].get<double>(), std::stod(coverage.back().at("reachable_fraction")), kFractionTol);
  EXPECT_NEAR(state["coverage"]["reachable_m3"].get<double>(), std::stod(coverage.back().at("reachable_m3")), kVolumeTolM3);
  EXPECT_GT(state["coverage"]["reachable_fraction"].get<double>(), 0.0);
  EXPECT_LE(state["coverage"]["reachable_fraction"].get<double>(), 1.0);
  // robots.csv: the last telemetry of each robot is the state's.
  std::map<int, std::map<std::string, std::string>> last_row;
  for (const auto& row : readCsv(run_dir + "/robots.csv")) last_row[std::stoi(row.at("robot"))] = row;
  ASSERT_EQ(last_row.size(), 2u);
  for (const nlohmann::json& r : state["robots"]) {
    const auto& row = last_row[r["robot"].get<int>()];
    EXPECT_EQ(r["components"].get<std::uint64_t>(), std::stoull(row.at("components")));
    EXPECT_EQ(r["views"].get<std::uint64_t>(), std::stoull(row.at("views")));
    EXPECT_EQ(r["novel_points_bytes"].get<std::uint64_t>(), std::stoull(row.at("novel_points_bytes")));
  }
  // monitor.json's summary: the same frames.
  std::ifstream summary_in(run_dir + "/monitor.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_in);
  EXPECT_EQ(state["frames_evaluated"], summary["summary"]["frames"]["evaluated"]);
  EXPECT_NEAR(summary["summary"]["coverage"]["reachable_fraction"].get<double>(), state["coverage"]["reachable_fraction"].get<double>(),
              kFractionTol);

  if (chromium) {
    // The page as a person sees it: drawn with data.
    const HeadlessBrowser browser(*HeadlessBrowser::find(), run_dir + "/logs/test_chromium_profile");
    const BrowserRun dom_run = browser.dumpDom("http://127.0.0.1:" + std::to_string(port) + "/", kScriptTimeMs, kBrowserTimeoutS);
    ASSERT_FALSE(dom_run.timed_out);
    const std::string& dom = dom_run.output;
    EXPECT_GE(std::atoi(attribute(dom, "data-draws").c_str()), 1) << dom.substr(0, 2000);
    EXPECT_EQ(attribute(dom, "data-robot-markers"), "2");
    EXPECT_GT(std::atoi(attribute(dom, "data-traffic-points").c_str()), 0);
    EXPECT_GT(std::atoi(attribute(dom, "data-entropy-points").c_str()), 0);
    EXPECT_EQ(attribute(dom, "data-ellipses"), std::to_string(state["ellipses_total"].get<std::size_t>()));
    EXPECT_NE(dom.find("<td>" + last_row[1].at("components") + "</td>"), std::string::npos) << "robot 1's components not in the table";
    EXPECT_GT(fs::file_size(run_dir + "/dashboard.png"), 20000u) << "screenshot looks empty";
    std::printf("dashboard screenshot of the run: %s/dashboard.png\n", run_dir.c_str());
    RecordProperty("screenshot", run_dir + "/dashboard.png");
  } else {
    std::printf("chromium is not installed: page and screenshot checks skipped\n");
  }
  EXPECT_EQ(launch.finish(run_dir), 0) << "launcher status (see " << run_dir << ".out)";
}

}  // namespace
}  // namespace murmur::monitor

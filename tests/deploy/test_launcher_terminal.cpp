// The launcher's console: on a terminal the monitor's live table is redrawn in place under the
// launcher's messages; through a pipe every process's output comes as prefixed plain lines.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/test_domain.h"

namespace murmur::launch {
namespace {

constexpr double kRunTimeoutS = 120.0;
const std::string kTableHeader = "robot state";  // first words of the live table's header (formatLiveTable)
const std::string kTableMarker = "\x1b[J";       // cursor-up, then clear to the end of the screen

struct LaunchOutput {
  int status = -1;
  std::string text;
};

std::string freshRunDir(const std::string& name) {
  const std::string dir = std::string(MURMUR_BINARY_DIR) + "/Testing/runs/" + name + "-" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(std::filesystem::path(dir).parent_path());
  return dir;
}

std::vector<std::string> launchArgs(const std::string& run_dir, const testing::TestDomains& domains, int port) {
  return {std::string(MURMUR_BINARY_DIR) + "/bin/murmur_launch",
          "--scenario", MURMUR_SOURCE_DIR "/deploy/scenarios/default.yaml",
          "--run-dir", run_dir,
          "--domain-base", std::to_string(domains.sim()),
          "--set", "team.robots=2",
          "--set", "duration_s=4.0",
          "--set", "clock.tick_period_s=0.1",
          "--set", "clock.max_real_time_factor=0",
          "--set", "planning.enabled=false",
          "--set", "monitor.print_period_s=0.2",
          "--set", "monitor.plots=false",
          "--set", "monitor.dashboard.screenshot=false",
          "--set", "monitor.dashboard.port=" + std::to_string(port)};
}

/// Runs the launcher with its stdout on `out_fd` (a pty slave or a pipe's write end) and reads
/// everything from `read_fd` until it exits.
LaunchOutput runLauncher(const std::vector<std::string>& args, int out_fd, int read_fd) {
  LaunchOutput result;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setsid();
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(out_fd, STDERR_FILENO);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_fd);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kRunTimeoutS);
  char buffer[8192];
  for (;;) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      break;
    }
    pollfd p{read_fd, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const ssize_t n = ::read(read_fd, buffer, sizeof buffer);
    if (n <= 0) break;  // EOF (pipe) or EIO (pty: every writer closed)
    result.text.append(buffer, static_cast<std::size_t>(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(read_fd);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  return result;
}

int portFor(int offset) { return 20000 + (::getpid() * 7 + offset) % 30000; }

TEST(LauncherTerminal, OnATerminalTheMonitorTableIsRedrawnInPlace) {
  testing::TestDomains domains;
  const std::string run_dir = freshRunDir("launch-tty");
  int master = -1, slave = -1;
  winsize size{};
  size.ws_row = 50;
  size.ws_col = 160;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, &size), 0);
  termios raw{};
  ::tcgetattr(slave, &raw);
  ::cfmakeraw(&raw);  // bytes as written: no newline translation
  ::tcsetattr(slave, TCSANOW, &raw);
  const int port = portFor(1);
  const LaunchOutput out = runLauncher(launchArgs(run_dir, domains, port), slave, master);
  ASSERT_EQ(out.status, 0) << out.text;

  // The dashboard URL comes first, before any table.
  const std::string url = "[launch] dashboard: http://127.0.0.1:" + std::to_string(port) + "/";
  const auto url_at = out.text.find(url);
  ASSERT_NE(url_at, std::string::npos) << out.text;
  EXPECT_LT(url_at, out.text.find(kTableHeader));
  // The table is drawn and redrawn in place: a cursor-up-and-clear followed by the header.
  const auto redraw = out.text.find(kTableMarker + kTableHeader);
  ASSERT_NE(redraw, std::string::npos) << "no in-place redraw of the live table:\n" << out.text;
  EXPECT_GT(out.text.find("F" + kTableMarker), 0u);
  EXPECT_NE(out.text.find("team "), std::string::npos);
  // The other processes' ordinary lines are only in their logs, not on the terminal.
  // The other processes' ordinary (info) lines are only in their logs, not on the terminal.
  EXPECT_EQ(out.text.find(" I ["), std::string::npos) << out.text;
  EXPECT_EQ(out.text.find("effective configuration:\n"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(run_dir + "/logs/world_sim.log"));
  EXPECT_NE(out.text.find("[launch] run completed"), std::string::npos);
}

TEST(LauncherTerminal, ThroughAPipeOnlyPrefixedPlainLines) {
  testing::TestDomains domains;
  const std::string run_dir = freshRunDir("launch-pipe");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const LaunchOutput out = runLauncher(launchArgs(run_dir, domains, portFor(2)), fds[1], fds[0]);
  ASSERT_EQ(out.status, 0) << out.text;
  EXPECT_EQ(out.text.find('\x1b'), std::string::npos) << "control characters in plain output";
  EXPECT_NE(out.text.find("[monitor] sim "), std::string::npos) << out.text;  // formatPlainLine
  EXPECT_NE(out.text.find("[world_sim] "), std::string::npos);
  // The effective configurations (hundreds of lines) stay in the logs: one line says where.
  EXPECT_NE(out.text.find("[launch] effective configuration of each process: "), std::string::npos);
  EXPECT_EQ(out.text.find("effective configuration:\n"), std::string::npos);
  EXPECT_LT(std::count(out.text.begin(), out.text.end(), '\n'), 200) << out.text;
}

}  // namespace
}  // namespace murmur::launch

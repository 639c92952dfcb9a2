#include <gtest/gtest.h>

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <string>

#include "monitor/terminal/terminal_view.h"

namespace murmur::monitor {
namespace {

LiveView sampleView(double sim_s) {
  LiveView v;
  v.sim_s = sim_s;
  v.duration_s = 20.0;
  v.explored_fraction = 0.25;
  v.frames_evaluated = 90;
  v.robots.push_back({.robot = 1, .state = "exploring", .components_kBps = 1.25, .supports_kBps = 0.25, .view_kBps = 0.2,
                      .telemetry_kBps = 0.1, .wire_kBps = 2.5, .components = 812, .views = 12});
  v.robots.push_back({.robot = 2, .state = "done", .components_kBps = 0.5, .view_kBps = 0.1, .telemetry_kBps = 0.1, .components = 640,
                      .views = 3});
  return v;
}

std::string readAll(int fd) {
  std::string out;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

TEST(TerminalView, ProgressBar) {
  EXPECT_EQ(formatProgressBar(0.5, 10), "[#####-----]");
  EXPECT_EQ(formatProgressBar(-1.0, 4), "[----]");
  EXPECT_EQ(formatProgressBar(3.0, 4), "[####]");
}

TEST(TerminalView, TableHasEveryRobotAndTheProgress) {
  const std::string table = formatLiveTable(sampleView(5.0));
  EXPECT_NE(table.find("components"), std::string::npos);
  EXPECT_NE(table.find("comp kB/s"), std::string::npos) << table;  // map deltas split into components and supports
  EXPECT_NE(table.find("supp kB/s"), std::string::npos) << table;
  EXPECT_NE(table.find("1.25"), std::string::npos) << table;
  EXPECT_NE(table.find("1.75"), std::string::npos) << table;  // the team's components: 1.25 + 0.5
  EXPECT_NE(table.find("exploring"), std::string::npos);
  EXPECT_NE(table.find("812"), std::string::npos);
  EXPECT_NE(table.find("team"), std::string::npos);
  EXPECT_NE(table.find("[##########------------------------------]"), std::string::npos) << table;  // 5 of 20 s
  EXPECT_NE(table.find("25.00 % of the box"), std::string::npos);
  EXPECT_NE(table.find("n/a"), std::string::npos);  // robot 2's wire bytes are not measured
  EXPECT_EQ(table.find("reachable"), std::string::npos) << "no coverage line before it is known";
}

TEST(TerminalView, TheReachableFractionHasItsOwnLine) {
  LiveView v = sampleView(5.0);
  v.reachable_computing = true;
  EXPECT_NE(formatLiveTable(v).find("covered  (computing the reachable volume)\n"), std::string::npos) << formatLiveTable(v);
  EXPECT_NE(formatPlainLine(v).find(" | covered: computing the reachable volume"), std::string::npos);
  v.reachable_computing = false;
  v.reachable_fraction = 0.5;
  v.reachable_m3 = 812.34;
  const std::string table = formatLiveTable(v);
  EXPECT_NE(table.find("covered  [####################--------------------]  50.00 % of the reachable 812.3 m3\n"), std::string::npos) << table;
  EXPECT_NE(formatPlainLine(v).find(" | covered 50.00 % of 812.3 m3 reachable"), std::string::npos) << formatPlainLine(v);
}

TEST(TerminalView, OnAPseudoTerminalTheTableIsRedrawnInPlace) {
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  struct termios raw;
  ::tcgetattr(slave, &raw);
  ::cfmakeraw(&raw);  // no newline translation: read back exactly what was written
  ::tcsetattr(slave, TCSANOW, &raw);
  TerminalView view(slave, TerminalView::Config{});
  EXPECT_TRUE(view.redraws());
  view.show(sampleView(1.0));
  view.show(sampleView(2.0));
  ::close(slave);
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  const std::string out = readAll(master);
  ::close(master);
  const std::string table = formatLiveTable(sampleView(2.0));
  const auto lines = std::count(table.begin(), table.end(), '\n');
  // The second drawing moves up over the first and clears, then draws the table again.
  const std::string redraw = "\x1b[" + std::to_string(lines) + "F\x1b[J";
  const auto at = out.find(redraw);
  ASSERT_NE(at, std::string::npos) << "no cursor-up redraw in the terminal output";
  EXPECT_EQ(out.substr(at + redraw.size()), table);
  EXPECT_EQ(out.substr(0, at), formatLiveTable(sampleView(1.0)));
}

TEST(TerminalView, WithoutATerminalOnlyPlainLines) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  TerminalView view(pipe_fds[1], TerminalView::Config{});
  EXPECT_FALSE(view.redraws());
  view.show(sampleView(1.0));
  view.show(sampleView(2.0));
  ::close(pipe_fds[1]);
  const std::string out = readAll(pipe_fds[0]);
  ::close(pipe_fds[0]);
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << "control characters in plain output";
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2);
  EXPECT_EQ(out, formatPlainLine(sampleView(1.0)) + formatPlainLine(sampleView(2.0)));
  EXPECT_NE(out.find("r1 exploring"), std::string::npos);
}

TEST(TerminalView, ModesOverrideTheDetection) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  EXPECT_TRUE(TerminalView(pipe_fds[1], TerminalView::Config{TerminalMode::kTable}).redraws());
  EXPECT_FALSE(TerminalView(pipe_fds[1], TerminalView::Config{TerminalMode::kPlain}).redraws());
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

}  // namespace
}  // namespace murmur::monitor

#include "monitor/terminal/terminal_view.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>

namespace murmur::monitor {

std::string formatProgressBar(double fraction, int width) {
  const int cells = std::max(0, width);
  const int full = std::clamp(static_cast<int>(std::clamp(fraction, 0.0, 1.0) * cells + 0.5), 0, cells);
  std::string bar;
  bar.reserve(static_cast<std::size_t>(cells) + 2);
  bar.push_back('[');
  bar.append(static_cast<std::size_t>(full), '#');
  bar.append(static_cast<std::size_t>(cells - full), '-');
  bar.push_back(']');
  return bar;
}

namespace {

std::string wireText(double kBps) {
  if (kBps < 0.0) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", kBps);
  return text;
}

}  // namespace

std::string formatLiveTable(const LiveView& view) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-5s %-10s %9s %9s %9s %9s %9s %11s %6s\n", "robot", "state", "map kB/s", "view kB/s",
                "tel kB/s", "pts kB/s", "wire kB/s", "components", "views");
  out += line;
  LiveRobotRow total;
  double wire_total_kBps = 0.0;
  bool wire_known = false;
  for (const LiveRobotRow& r : view.robots) {
    std::snprintf(line, sizeof line, "%-5d %-10s %9.2f %9.2f %9.2f %9.2f %9s %11u %6u\n", r.robot, r.state.c_str(), r.map_kBps,
                  r.view_kBps, r.telemetry_kBps, r.points_kBps, wireText(r.wire_kBps).c_str(), r.components, r.views);
    out += line;
    total.map_kBps += r.map_kBps;
    total.view_kBps += r.view_kBps;
    total.telemetry_kBps += r.telemetry_kBps;
    total.points_kBps += r.points_kBps;
    if (r.wire_kBps >= 0.0) {
      wire_total_kBps += r.wire_kBps;
      wire_known = true;
    }
  }
  std::snprintf(line, sizeof line, "%-5s %-10s %9.2f %9.2f %9.2f %9.2f %9s\n", "team", "", total.map_kBps, total.view_kBps,
                total.telemetry_kBps, total.points_kBps, wireText(wire_known ? wire_total_kBps : -1.0).c_str());
  out += line;
  const double time_fraction = view.duration_s > 0.0 ? view.sim_s / view.duration_s : 0.0;
  std::snprintf(line, sizeof line, "sim      %s %7.1f / %.1f s\n", formatProgressBar(time_fraction, 40).c_str(), view.sim_s,
                view.duration_s);
  out += line;
  if (view.explored_fraction >= 0.0) {
    std::snprintf(line, sizeof line, "explored %s %6.2f %% of the box, %llu frames evaluated, %llu dropped\n",
                  formatProgressBar(view.explored_fraction, 40).c_str(), 100.0 * view.explored_fraction,
                  static_cast<unsigned long long>(view.frames_evaluated), static_cast<unsigned long long>(view.frames_dropped));
    out += line;
  }
  return out;
}

std::string formatPlainLine(const LiveView& view) {
  char part[256];
  std::snprintf(part, sizeof part, "sim %.1f/%.1f s", view.sim_s, view.duration_s);
  std::string out = part;
  if (view.explored_fraction >= 0.0) {
    std::snprintf(part, sizeof part, " | explored %.2f %% (%llu frames, %llu dropped)", 100.0 * view.explored_fraction,
                  static_cast<unsigned long long>(view.frames_evaluated), static_cast<unsigned long long>(view.frames_dropped));
    out += part;
  }
  for (const LiveRobotRow& r : view.robots) {
    std::snprintf(part, sizeof part, " | r%d %s map %.2f view %.2f tel %.2f pts %.2f wire %s kB/s, %u comp, %u views", r.robot,
                  r.state.c_str(), r.map_kBps, r.view_kBps, r.telemetry_kBps, r.points_kBps, wireText(r.wire_kBps).c_str(),
                  r.components, r.views);
    out += part;
  }
  return out + "\n";
}

TerminalView::TerminalView(int fd, Config config)
    : fd_(fd), redraw_(config.mode == TerminalMode::kTable || (config.mode == TerminalMode::kAuto && ::isatty(fd) == 1)) {}

void TerminalView::write(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // a closed terminal must not stop the monitor
    done += static_cast<std::size_t>(n);
  }
}

void TerminalView::show(const LiveView& view) {
  if (!redraw_) {
    write(formatPlainLine(view));
    return;
  }
  const std::string table = formatLiveTable(view);
  std::string frame;
  // Move up over the previous drawing and clear to the end of the screen, then draw.
  if (lines_drawn_ > 0) frame += "\x1b[" + std::to_string(lines_drawn_) + "F\x1b[J";
  frame += table;
  lines_drawn_ = static_cast<int>(std::count(table.begin(), table.end(), '\n'));
  write(frame);
}

}  // namespace murmur::monitor

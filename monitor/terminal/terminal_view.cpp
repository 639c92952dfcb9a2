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

/// "payload" or, with wire bytes measured, "payload/wire".
std::string kindText(double payload_kBps, double wire_kBps) {
  char text[48];
  if (wire_kBps < 0.0) std::snprintf(text, sizeof text, "%.2f", payload_kBps);
  else std::snprintf(text, sizeof text, "%.1f/%.1f", payload_kBps, wire_kBps);
  return text;
}

double addKnown(double sum, double v) { return v < 0.0 ? sum : std::max(0.0, sum) + v; }

}  // namespace

std::string formatLiveTable(const LiveView& view) {
  std::string out;
  char line[320];
  const char* format = "%-5s %-10s %10s %10s %10s %10s %10s %6s %6s %7s %10s %6s\n";
  std::snprintf(line, sizeof line, format, "robot", "state", "comp kB/s", "supp kB/s", "view kB/s", "tel kB/s", "pts kB/s", "stats",
                "proto", "wire", "components", "views");
  out += line;
  LiveRobotRow total;
  total.components_wire_kBps = total.supports_wire_kBps = total.view_wire_kBps = total.telemetry_wire_kBps = total.points_wire_kBps = -1.0;
  total.statistics_wire_kBps = total.protocol_wire_kBps = total.wire_kBps = -1.0;
  for (const LiveRobotRow& r : view.robots) {
    std::snprintf(line, sizeof line, format, std::to_string(r.robot).c_str(), r.state.c_str(),
                  kindText(r.components_kBps, r.components_wire_kBps).c_str(), kindText(r.supports_kBps, r.supports_wire_kBps).c_str(),
                  kindText(r.view_kBps, r.view_wire_kBps).c_str(), kindText(r.telemetry_kBps, r.telemetry_wire_kBps).c_str(),
                  kindText(r.points_kBps, r.points_wire_kBps).c_str(), wireText(r.statistics_wire_kBps).c_str(),
                  wireText(r.protocol_wire_kBps).c_str(), wireText(r.wire_kBps).c_str(), std::to_string(r.components).c_str(),
                  std::to_string(r.views).c_str());
    out += line;
    total.components_kBps += r.components_kBps;
    total.supports_kBps += r.supports_kBps;
    total.view_kBps += r.view_kBps;
    total.telemetry_kBps += r.telemetry_kBps;
    total.points_kBps += r.points_kBps;
    total.components_wire_kBps = addKnown(total.components_wire_kBps, r.components_wire_kBps);
    total.supports_wire_kBps = addKnown(total.supports_wire_kBps, r.supports_wire_kBps);
    total.view_wire_kBps = addKnown(total.view_wire_kBps, r.view_wire_kBps);
    total.telemetry_wire_kBps = addKnown(total.telemetry_wire_kBps, r.telemetry_wire_kBps);
    total.points_wire_kBps = addKnown(total.points_wire_kBps, r.points_wire_kBps);
    total.statistics_wire_kBps = addKnown(total.statistics_wire_kBps, r.statistics_wire_kBps);
    total.protocol_wire_kBps = addKnown(total.protocol_wire_kBps, r.protocol_wire_kBps);
    total.wire_kBps = addKnown(total.wire_kBps, r.wire_kBps);
  }
  std::snprintf(line, sizeof line, "%-5s %-10s %10s %10s %10s %10s %10s %6s %6s %7s\n", "team", "",
                kindText(total.components_kBps, total.components_wire_kBps).c_str(),
                kindText(total.supports_kBps, total.supports_wire_kBps).c_str(),
                kindText(total.view_kBps, total.view_wire_kBps).c_str(), kindText(total.telemetry_kBps, total.telemetry_wire_kBps).c_str(),
                kindText(total.points_kBps, total.points_wire_kBps).c_str(), wireText(total.statistics_wire_kBps).c_str(),
                wireText(total.protocol_wire_kBps).c_str(), wireText(total.wire_kBps).c_str());
  out += line;
  out += total.wire_kBps < 0.0 ? "payload kB/s per simulated s; wire n/a (robots publish no RTPS_SENT statistics)\n"
                               : "payload/wire kB/s per simulated s; wire per kind apportioned from RTPS_SENT (docs/monitor.md)\n";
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
  if (view.reachable_fraction >= 0.0) {
    std::snprintf(line, sizeof line, "covered  %s %6.2f %% of the reachable %.1f m3\n", formatProgressBar(view.reachable_fraction, 40).c_str(),
                  100.0 * view.reachable_fraction, view.reachable_m3);
    out += line;
  } else if (view.reachable_computing) {
    out += "covered  (computing the reachable volume)\n";
  }
  return out;
}

std::string formatPlainLine(const LiveView& view) {
  char part[400];
  std::snprintf(part, sizeof part, "sim %.1f/%.1f s", view.sim_s, view.duration_s);
  std::string out = part;
  if (view.explored_fraction >= 0.0) {
    std::snprintf(part, sizeof part, " | explored %.2f %% (%llu frames, %llu dropped)", 100.0 * view.explored_fraction,
                  static_cast<unsigned long long>(view.frames_evaluated), static_cast<unsigned long long>(view.frames_dropped));
    out += part;
  }
  if (view.reachable_fraction >= 0.0) {
    std::snprintf(part, sizeof part, " | covered %.2f %% of %.1f m3 reachable", 100.0 * view.reachable_fraction, view.reachable_m3);
    out += part;
  } else if (view.reachable_computing) {
    out += " | covered: computing the reachable volume";
  }
  for (const LiveRobotRow& r : view.robots) {
    std::snprintf(part, sizeof part, " | r%d %s comp %s supp %s view %s tel %s pts %s stats %s proto %s wire %s kB/s, %u comp, %u views", r.robot,
                  r.state.c_str(), kindText(r.components_kBps, r.components_wire_kBps).c_str(),
                  kindText(r.supports_kBps, r.supports_wire_kBps).c_str(), kindText(r.view_kBps, r.view_wire_kBps).c_str(),
                  kindText(r.telemetry_kBps, r.telemetry_wire_kBps).c_str(), kindText(r.points_kBps, r.points_wire_kBps).c_str(),
                  wireText(r.statistics_wire_kBps).c_str(), wireText(r.protocol_wire_kBps).c_str(), wireText(r.wire_kBps).c_str(),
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

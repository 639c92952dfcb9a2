#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/config/config_issues.h"

namespace murmur::monitor {

/// How the live view is drawn.
enum class TerminalMode { kAuto, kTable, kPlain };
/// YAML spellings of TerminalMode.
constexpr std::array<std::pair<TerminalMode, const char*>, 3> enumNames(TerminalMode) {
  return {{{TerminalMode::kAuto, "auto"}, {TerminalMode::kTable, "table"}, {TerminalMode::kPlain, "plain"}}};
}

/// One robot's line of the live view. Rates are payload kB/s over the sliding window.
struct LiveRobotRow {
  int robot = 0;
  std::string state;              ///< last telemetry state, "?" before the first
  double components_kBps = 0.0;   ///< MapDelta payload: the components part (docs/monitor.md)
  double supports_kBps = 0.0;     ///< MapDelta payload: the support-update part
  double view_kBps = 0.0;         ///< ViewDelta payload
  double telemetry_kBps = 0.0;
  double points_kBps = 0.0;       ///< PointDelta payload (baseline E2)
  double wire_kBps = -1.0;        ///< RTPS bytes on the wire, every kind; < 0: not measured
  std::uint32_t components = 0;
  std::uint32_t views = 0;
  double components_wire_kBps = -1.0;  ///< the wire bytes apportioned to each kind (docs/monitor.md); < 0: not measured
  double supports_wire_kBps = -1.0;
  double view_wire_kBps = -1.0;
  double telemetry_wire_kBps = -1.0;
  double points_wire_kBps = -1.0;
  double statistics_wire_kBps = -1.0;  ///< the RTPS_SENT statistics samples themselves
  double protocol_wire_kBps = -1.0;    ///< discovery, heartbeats, acknacks, resends
};

/// Everything the live view shows at one moment.
struct LiveView {
  double sim_s = 0.0;
  double duration_s = 0.0;        ///< simulated seconds of the run
  double explored_fraction = -1.0;  ///< entropy reduction / box entropy; < 0: no evaluation
  double reachable_fraction = -1.0;  ///< observed / reachable volume (docs/evaluation.md); < 0: not known
  double reachable_m3 = 0.0;         ///< the reachable volume
  bool reachable_computing = false;  ///< the reachable volume is still being computed
  std::uint64_t frames_evaluated = 0;
  std::uint64_t frames_dropped = 0;
  std::vector<LiveRobotRow> robots;
};

/// "[#####-----]" of `width` cells for a fraction in [0, 1] (clamped).
std::string formatProgressBar(double fraction, int width);
/// The iftop-like table: a header, one line per robot, a team total and the progress lines.
std::string formatLiveTable(const LiveView& view);
/// One plain line for logs (no control characters).
std::string formatPlainLine(const LiveView& view);

/// Writes the live view to a file descriptor: on a terminal (or in kTable mode) the table is
/// redrawn in place with ANSI cursor movements; otherwise one plain line per call.
class TerminalView {
 public:
  struct Config {
    TerminalMode mode = TerminalMode::kAuto;  ///< auto: table when the descriptor is a terminal

    template <class V>
    void visitFields(V& v) {
      v("mode", mode);
    }
    void validate(murmur::config::Issues& /*issues*/) const {}
  };

  /// Draws on `fd` (not owned; e.g. STDOUT_FILENO).
  TerminalView(int fd, Config config);

  /// True when show() redraws the table in place.
  bool redraws() const { return redraw_; }
  /// Shows the view (thread-compatible: call from one thread).
  void show(const LiveView& view);

 private:
  void write(const std::string& text);

  int fd_;
  bool redraw_;
  int lines_drawn_ = 0;
};

}  // namespace murmur::monitor

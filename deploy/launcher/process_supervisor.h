#pragma once

#include <sys/types.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace murmur::launch {

/// A process to start.
struct ProcessSpec {
  std::string name;               ///< label for prefixes and logs ("robot_2")
  std::string role;               ///< "world_sim", "robot", "monitor"
  std::vector<std::string> argv;  ///< argv[0] is the executable path
  std::string log_path;           ///< its stdout+stderr are copied here
  bool live_view = false;         ///< its stdout is the live table (relayed raw in ConsoleMode::kLiveView)
};

/// A process's end.
struct ProcessExit {
  int exit_code = -1;  ///< exit status, -1 if killed by a signal
  int signal = 0;      ///< the killing signal, 0 if it exited
  double cpu_s = -1.0;  ///< user + system CPU time of the process (wait4's rusage), s; -1 unknown
  bool success() const { return exit_code == 0 && signal == 0; }
  std::string describe() const;
};

/// How the children's output reaches our stdout.
enum class ConsoleMode {
  kLines,     ///< every line, "[name] "-prefixed (pipes, CI, logs)
  kLiveView,  ///< a terminal: the live-view child's table redrawn in place; of the others only warnings and errors, above it
  kLogOnly,   ///< nothing on the console, everything in the log files
};

/// True for a log line worth showing on the console in kLiveView mode (spdlog warning, error
/// or critical; or an unformatted line that mentions an error or a warning).
bool isNotableLine(const std::string& line);
/// True for a line in the process loggers' format ("HH:MM:SS.mmm L [tag] ...").
bool isLoggerLine(const std::string& line);

/// Starts child processes, copies their output line by line to their log files and to our
/// stdout (ConsoleMode), and reaps them. Single-threaded: call `pump` in a loop.
class ProcessSupervisor {
 public:
  struct Child {
    ProcessSpec spec;
    pid_t pid = -1;
    int out_fd = -1;          ///< stdout+stderr (stderr only for the live view in kLiveView)
    int view_fd = -1;         ///< the live view's stdout in kLiveView, else -1
    int log_fd = -1;
    std::string pending;      ///< partial line
    bool in_config_block = false;  ///< inside a multi-line "effective configuration:" message
    std::optional<ProcessExit> exit;
  };

  ProcessSupervisor() = default;
  ~ProcessSupervisor();
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;

  /// Sets how output is shown; call before the first start().
  void setConsoleMode(ConsoleMode mode) { mode_ = mode; }
  ConsoleMode consoleMode() const { return mode_; }
  /// Forks and execs; throws std::runtime_error if it cannot. Returns the child's index.
  std::size_t start(const ProcessSpec& spec);
  /// Copies available output (waiting at most timeout_ms) and reaps exited children.
  /// Calls `on_exit` once for each child that ended.
  void pump(int timeout_ms, const std::function<void(const Child&)>& on_exit);
  /// Prints one of our own lines (above the live table in kLiveView mode).
  void announce(const std::string& line);
  /// Sends `sig` to every running child.
  void signalAll(int sig);
  /// Sends `sig` to the running children of a role.
  void signalRole(const std::string& role, int sig);
  bool anyRunning() const;
  bool roleRunning(const std::string& role) const;
  const std::vector<Child>& children() const { return children_; }
  /// Warnings and errors seen in the children's output so far (isNotableLine).
  int notableLines() const { return notable_lines_; }

 private:
  void copyOutput(Child& child, bool flush_partial);
  void copyView(Child& child);
  void emitLine(Child& child, const std::string& line);
  void showAboveTable(const std::string& text);
  void flushHeld();
  void writeOut(const std::string& text);

  ConsoleMode mode_ = ConsoleMode::kLines;
  std::vector<Child> children_;
  std::string frame_;       ///< the live table as last drawn (after its last clear sequence)
  bool view_open_ = false;  ///< a live-view child is drawing
  std::string held_;        ///< console lines waiting for the table to be complete
  int notable_lines_ = 0;
};

}  // namespace murmur::launch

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
};

/// A process's end.
struct ProcessExit {
  int exit_code = -1;  ///< exit status, -1 if killed by a signal
  int signal = 0;      ///< the killing signal, 0 if it exited
  bool success() const { return exit_code == 0 && signal == 0; }
  std::string describe() const;
};

/// Starts child processes, copies their output line by line to our stdout with a
/// "[name] " prefix and to their log files, and reaps them. Single-threaded: call `pump`
/// in a loop.
class ProcessSupervisor {
 public:
  struct Child {
    ProcessSpec spec;
    pid_t pid = -1;
    int out_fd = -1;
    int log_fd = -1;
    std::string pending;  ///< partial line
    std::optional<ProcessExit> exit;
  };

  ProcessSupervisor() = default;
  ~ProcessSupervisor();
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;

  /// Forks and execs; throws std::runtime_error if it cannot. Returns the child's index.
  std::size_t start(const ProcessSpec& spec);
  /// Copies available output (waiting at most timeout_ms) and reaps exited children.
  /// Calls `on_exit` once for each child that ended.
  void pump(int timeout_ms, const std::function<void(const Child&)>& on_exit);
  /// Sends `sig` to every running child.
  void signalAll(int sig);
  /// Sends `sig` to the running children of a role.
  void signalRole(const std::string& role, int sig);
  bool anyRunning() const;
  bool roleRunning(const std::string& role) const;
  const std::vector<Child>& children() const { return children_; }

 private:
  void copyOutput(Child& child, bool flush_partial);
  void emitLine(Child& child, const std::string& line);

  std::vector<Child> children_;
};

}  // namespace murmur::launch

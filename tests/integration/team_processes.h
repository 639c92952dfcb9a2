#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/sharing/store_digest.h"

namespace murmur::testing {

/// world_sim and robot_agent processes started one by one (not through the launcher), so that
/// a test can start a robot late, kill one with SIGKILL and restart it. Every child is killed
/// when the object goes away.
class TeamProcesses {
 public:
  /// Common arguments of every process: `--scenario`, `--run-dir`, `--set` overrides.
  TeamProcesses(std::string scenario, std::string run_dir, std::vector<std::string> overrides);
  ~TeamProcesses();

  /// Starts `exe` (in the build's bin folder) with the common arguments and `extra`; its
  /// output goes to <run_dir>/logs/<name>.log (appended: a restart keeps the first run's log).
  /// A non-empty `wrapper` (absolute argv[0], e.g. `ip netns exec NS`) runs in front of it and
  /// must exec the program in place, so that the pid and signals are the program's own.
  pid_t start(const std::string& name, const std::string& exe, const std::vector<std::string>& extra = {},
              const std::vector<std::string>& wrapper = {});
  /// Sends `signal` to the process started as `name`.
  bool signal(const std::string& name, int signal);
  /// Waits until `name` exits (at most `timeout_s`); its exit status, or -signal, or -1000 on timeout.
  int wait(const std::string& name, double timeout_s);
  /// Waits until the log of `name` contains `text` (at most `timeout_s`).
  bool waitForLog(const std::string& name, const std::string& text, double timeout_s) const;
  /// The log of `name`.
  std::string log(const std::string& name) const;
  /// The tails of every log, for failure messages.
  std::string logs() const;

 private:
  std::string scenario_;
  std::string run_dir_;
  std::vector<std::string> overrides_;
  std::map<std::string, pid_t> running_;
  std::vector<std::string> names_;
};

/// A robot's final map dump (maps/robot_K.gmm) as its digest and ids.
struct MapDump {
  bool ok = false;
  std::string message;
  sharing::StoreDigest digest;
  std::vector<mapping::ComponentId> ids;               ///< ascending
  std::vector<mapping::GaussianComponent> components;  ///< in the order of `ids`
};
/// Reads a map dump; `ok` false with the loader's message when it is missing or bad.
MapDump readMapDump(const std::string& path);

/// GoogleTest expectations that maps/robot_1..robots.gmm under `run_dir` are one store: the
/// same digest everywhere, holding exactly the union of what each robot holds of its own.
/// `logs` is appended to failure messages.
void expectConverged(const std::string& run_dir, int robots, const std::string& logs);

}  // namespace murmur::testing

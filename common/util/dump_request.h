#pragma once

namespace murmur::util {

/// "Write your outputs now" requests sent to a process with SIGUSR1 (e.g. `kill -USR1 <pid>`
/// to dump a robot's map mid-run).
class DumpRequest {
 public:
  /// Installs the SIGUSR1 handler. Idempotent.
  static void install();
  /// True once per request received since the last call.
  static bool take();
};

}  // namespace murmur::util

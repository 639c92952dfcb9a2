#pragma once

#include <atomic>
#include <chrono>

namespace murmur::util {

/// Process-wide stop request set by SIGINT/SIGTERM (installed once by `installSignalHandlers`).
class Shutdown {
 public:
  /// Installs handlers for SIGINT and SIGTERM that request a stop. Idempotent.
  static void installSignalHandlers();
  /// True once a stop was requested (by a signal or by `request`).
  static bool requested();
  /// Requests a stop from code.
  static void request();
  /// The signal that requested the stop, 0 if none.
  static int signal();
  /// Sleeps up to `duration`, returning early (true) when a stop is requested.
  static bool sleepFor(std::chrono::milliseconds duration);
};

}  // namespace murmur::util

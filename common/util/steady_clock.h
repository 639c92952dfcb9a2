#pragma once

#include <chrono>

namespace murmur::util {

/// Seconds on the monotonic clock (arbitrary epoch): for wall-time pacing, timeouts and
/// measurements in the process adapters, never inside an algorithm.
inline double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace murmur::util

#pragma once

#include <cstdint>
#include <string>

namespace murmur::robot_agent {

/// Persists a robot's incarnation counter so that a restarted robot never reuses a
/// component id (ids embed the incarnation). The file is replaced atomically.
class IncarnationStore {
 public:
  /// `dir` is created if missing.
  IncarnationStore(std::string dir, int robot);
  /// Reads the last incarnation (0 if none), stores and returns the next one. Throws
  /// std::runtime_error naming the file if it cannot be read or written.
  std::uint16_t next();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace murmur::robot_agent

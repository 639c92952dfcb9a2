#pragma once

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

namespace murmur::sharing {

/// A CSV of a robot's store digest over time, for convergence measurements
/// (deploy/netns/convergence_times.py): one line per change, appended, flushed at once, so a
/// killed robot leaves every line it wrote. Columns: wall_unix_s, tick, incarnation, event,
/// components, own_components, digest (hex).
class DigestTrace {
 public:
  /// Opens (appends to) `path`, writing the header if the file is new; nullopt with the reason if it cannot.
  static std::optional<std::string> open(const std::string& path, DigestTrace& out);

  /// Appends a line unless `event` is "change" and the digest equals the last one recorded.
  void record(double wall_unix_s, std::uint32_t tick, std::uint16_t incarnation, const std::string& event,
              std::uint64_t components, std::uint64_t own_components, std::uint64_t digest);
  /// True once open succeeded.
  bool isOpen() const { return out_.is_open(); }

 private:
  std::ofstream out_;
  std::optional<std::pair<std::uint64_t, std::uint64_t>> last_;  ///< (components, digest) last written
};

}  // namespace murmur::sharing

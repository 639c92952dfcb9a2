#pragma once

#include <optional>
#include <string>

#include "robot_agent/sharing/store_checkpoint.h"

namespace murmur::robot_agent {

/// The file adapter of a robot's store checkpoint (`<state dir>/robot_K.ckpt`): written
/// atomically (temp file, fsync, rename), so a crash mid-write leaves the previous
/// checkpoint; read back with every defect reported, never thrown (docs/sharing.md).
class CheckpointFile {
 public:
  /// What reading found.
  struct Loaded {
    /// kNone: no file (first start); kUnusable: a file that cannot be used (see message).
    enum class Status { kNone, kOk, kUnusable };
    Status status = Status::kNone;
    std::string message;             ///< names the file and the defect when kUnusable
    sharing::Checkpoint checkpoint;  ///< valid when kOk
  };

  /// The checkpoint of `robot` in `dir` (which must exist).
  CheckpointFile(const std::string& dir, int robot);

  /// Writes `checkpoint` atomically; the error in words if it failed (the old file stays).
  std::optional<std::string> save(const sharing::Checkpoint& checkpoint) const;
  /// Reads the file; a checkpoint of another robot is kUnusable.
  Loaded load() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int robot_;
};

}  // namespace murmur::robot_agent

#pragma once

#include <string>

#include "robot_agent/mapping/gmm/gmm_store.h"

namespace murmur::mapping {

/// File adapter of the GMM store (binary export/import and PLY), kept apart from the pure
/// store and codec. Errors are returned, never thrown.
class GmmFile {
 public:
  /// Outcome of a file operation; `message` names the path and the reason.
  struct Result {
    bool ok = false;
    std::string message;
    std::size_t components = 0;  ///< written or loaded
  };

  /// Writes every component of `store` (sorted by id) in the binary format of gmm_codec.h.
  static Result save(const std::string& path, const GmmStore& store);
  /// Reads a binary file and inserts its components into `store`; on any error (missing,
  /// truncated, corrupt, duplicate id) the store is left unchanged.
  static Result load(const std::string& path, GmmStore& store);
  /// Writes the PLY view of `store` for point-cloud viewers.
  static Result writePly(const std::string& path, const GmmStore& store);
};

}  // namespace murmur::mapping

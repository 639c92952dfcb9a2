#pragma once

#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace murmur::logging {

/// Creates the process's one named logger (stderr, optionally also a file), sets it as the
/// default and returns it. `tag` goes into every line (e.g. "robot 2"); `level` is an spdlog
/// level name (trace, debug, info, warn, error, critical, off). Throws std::invalid_argument
/// on an unknown level.
std::shared_ptr<spdlog::logger> makeProcessLogger(const std::string& name, const std::string& tag, const std::string& level,
                                                  const std::string& file_path = "");

/// Parses an spdlog level name; throws std::invalid_argument naming the valid ones.
spdlog::level::level_enum parseLevel(const std::string& level);

}  // namespace murmur::logging

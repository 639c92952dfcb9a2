#include "common/logging/logging.h"

#include <stdexcept>
#include <vector>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>

namespace murmur::logging {

spdlog::level::level_enum parseLevel(const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off")
    throw std::invalid_argument("unknown log level '" + level + "' (use trace, debug, info, warn, error, critical or off)");
  return parsed;
}

std::shared_ptr<spdlog::logger> makeProcessLogger(const std::string& name, const std::string& tag, const std::string& level,
                                                  const std::string& file_path) {
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_sink_mt>());
  if (!file_path.empty()) sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(file_path, true));
  auto logger = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
  logger->set_pattern("%H:%M:%S.%e %^%L%$ [" + tag + "] %v");
  logger->set_level(parseLevel(level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
  return logger;
}

}  // namespace murmur::logging

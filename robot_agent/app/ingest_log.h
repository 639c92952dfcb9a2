#pragma once

#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "idl/telemetry.h"
#include "robot_agent/dds/robot_bus.h"

namespace murmur::robot_agent {

/// Samples the ingest limits dropped, all senders and reasons (over rate, too large, untracked, queue full).
std::uint64_t ingestDropped(const IngestReport& report);
/// Fills telemetry's ingest counters (summed over senders) from the bus's report.
void setIngestCounts(msg::Telemetry& telemetry, const IngestReport& report);

/// Says in the robot's log what the bus's ingest limits dropped: a line when the count grew,
/// at most once per period (wall seconds) unless forced.
class IngestLog {
 public:
  IngestLog(double period_s, std::shared_ptr<spdlog::logger> log) : period_s_(period_s), log_(std::move(log)) {}

  /// Logs the drops in `report` since the last line, if due at wall time now_s (or `force`).
  void update(const IngestReport& report, double now_s, bool force);

 private:
  double period_s_;
  std::shared_ptr<spdlog::logger> log_;
  double last_log_s_ = -1e9;
  std::uint64_t logged_ = 0;  ///< dropped samples already reported
};

}  // namespace murmur::robot_agent

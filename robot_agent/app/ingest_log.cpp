#include "robot_agent/app/ingest_log.h"

#include <string>

#include <fmt/format.h>

namespace murmur::robot_agent {

std::uint64_t ingestDropped(const IngestReport& report) {
  return report.over_rate_samples + report.too_large_samples + report.untracked_dropped + report.queue_dropped;
}

void setIngestCounts(msg::Telemetry& telemetry, const IngestReport& report) {
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;
  for (const auto& [sender, counts] : report.by_sender) {
    samples += counts.accepted_samples;
    bytes += counts.accepted_bytes;
  }
  telemetry.ingest_accepted_samples(samples);
  telemetry.ingest_accepted_bytes(bytes);
  telemetry.ingest_over_rate_samples(report.over_rate_samples);
  telemetry.ingest_too_large_samples(report.too_large_samples);
  telemetry.ingest_untracked_dropped(report.untracked_dropped);
  telemetry.ingest_queue_dropped(report.queue_dropped);
}

void IngestLog::update(const IngestReport& report, double now_s, bool force) {
  if (!force && now_s - last_log_s_ < period_s_) return;
  const std::uint64_t dropped = ingestDropped(report);
  if (dropped == logged_) return;
  std::string senders;
  for (const auto& [sender, c] : report.by_sender) {
    if (c.over_rate_samples + c.too_large_samples == 0) continue;
    senders += fmt::format("{}robot {}: {} over rate ({} B), {} too large", senders.empty() ? "" : "; ", c.claimed_robot,
                           c.over_rate_samples, c.over_rate_bytes, c.too_large_samples);
  }
  log_->warn("ingest limits dropped {} TEAM samples since the last report ({} in all: {} over rate, {} too large, {} of "
             "untracked senders, {} from full queues){}{}",
             dropped - logged_, dropped, report.over_rate_samples, report.too_large_samples, report.untracked_dropped,
             report.queue_dropped, senders.empty() ? "" : "; by sender: ", senders);
  logged_ = dropped;
  last_log_s_ = now_s;
}

}  // namespace murmur::robot_agent

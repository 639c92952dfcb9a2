#include "monitor/traffic/wire_meter.h"

#include <algorithm>

namespace murmur::monitor {

std::uint64_t WireMeter::Participant::packets() const {
  std::uint64_t sum = 0;
  for (const auto& [locator, c] : per_locator) sum += c.packets;
  return sum;
}

std::uint64_t WireMeter::Participant::bytes() const {
  std::uint64_t sum = 0;
  for (const auto& [locator, c] : per_locator) sum += c.bytes;
  return sum;
}

int WireMeter::Participant::destinations() const {
  int n = 0;
  for (const auto& [locator, c] : per_locator) n += c.bytes > 0 ? 1 : 0;
  return n;
}

void WireMeter::learnParticipant(const ParticipantPrefix& participant, int robot) { robot_of_[participant] = robot; }

void WireMeter::record(const WireSample& sample, double now_s) {
  Participant& p = participants_[sample.participant];
  ++p.statistics_samples;
  p.statistics_bytes += sample.payload_bytes;
  Counts& counts = p.per_locator[sample.locator];
  if (sample.bytes >= counts.bytes) {  // reports may arrive out of order; counters only grow
    counts.packets = sample.packets;
    counts.bytes = sample.bytes;
  }
  p.history.push_back({now_s, p.bytes(), p.statistics_bytes});
}

std::map<int, WireTotals> WireMeter::perRobot(double now_s) {
  std::map<int, WireTotals> out;
  for (auto& [prefix, p] : participants_) {
    auto robot = robot_of_.find(prefix);
    if (robot == robot_of_.end()) continue;
    // Keep one point at or before the window start, so the rate spans the whole window.
    while (p.history.size() > 1 && p.history[1].time_s <= now_s - config_.window_s) p.history.pop_front();
    WireTotals& t = out[robot->second];
    const std::uint64_t bytes = p.bytes();
    t.packets += p.packets();
    t.bytes += bytes;
    t.destinations = std::max(t.destinations, p.destinations());
    t.statistics_samples += p.statistics_samples;
    t.statistics_bytes += p.statistics_bytes;
    if (!p.history.empty()) {
      // Bytes since the oldest point kept, over the time it spans (at most the window): a
      // participant first heard inside the window is measured from its first report.
      const Point& first = p.history.front();
      const double span_s = std::min(config_.window_s, now_s - first.time_s);
      if (span_s > 0.1 * config_.window_s) {
        t.bytes_per_s += static_cast<double>(bytes - first.bytes) / span_s;
        t.statistics_bytes_per_s += static_cast<double>(p.statistics_bytes - first.statistics_bytes) / span_s;
      }
    }
  }
  return out;
}

std::uint64_t WireMeter::unattributedBytes() const {
  std::uint64_t sum = 0;
  for (const auto& [prefix, p] : participants_)
    if (robot_of_.find(prefix) == robot_of_.end()) sum += p.bytes();
  return sum;
}

}  // namespace murmur::monitor

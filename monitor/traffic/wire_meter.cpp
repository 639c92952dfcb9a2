#include "monitor/traffic/wire_meter.h"

#include <algorithm>

namespace murmur::monitor {

std::uint64_t WireMeter::Participant::packets() const {
  std::uint64_t sum = 0;
  for (const auto& [locator, counts] : per_locator) sum += counts.first;
  return sum;
}

std::uint64_t WireMeter::Participant::bytes() const {
  std::uint64_t sum = 0;
  for (const auto& [locator, counts] : per_locator) sum += counts.second;
  return sum;
}

void WireMeter::learnParticipant(const ParticipantPrefix& participant, int robot) { robot_of_[participant] = robot; }

void WireMeter::record(const WireSample& sample, double now_s) {
  Participant& p = participants_[sample.participant];
  auto& counts = p.per_locator[sample.locator];
  if (sample.bytes < counts.second) return;  // reports may arrive out of order; counters only grow
  counts = {sample.packets, sample.bytes};
  p.history.emplace_back(now_s, p.bytes());
}

std::map<int, WireTotals> WireMeter::perRobot(double now_s) {
  std::map<int, WireTotals> out;
  for (auto& [prefix, p] : participants_) {
    auto robot = robot_of_.find(prefix);
    if (robot == robot_of_.end()) continue;
    // Keep one point at or before the window start, so the rate spans the whole window.
    while (p.history.size() > 1 && p.history[1].first <= now_s - config_.window_s) p.history.pop_front();
    WireTotals& t = out[robot->second];
    t.packets += p.packets();
    t.bytes += p.bytes();
    if (!p.history.empty()) {
      // Bytes since the oldest point kept, over the time it spans (at most the window): a
      // participant first heard inside the window is measured from its first report.
      const double span_s = std::min(config_.window_s, now_s - p.history.front().first);
      if (span_s > 0.1 * config_.window_s) t.bytes_per_s += static_cast<double>(p.bytes() - p.history.front().second) / span_s;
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

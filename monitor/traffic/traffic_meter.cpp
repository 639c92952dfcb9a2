#include "monitor/traffic/traffic_meter.h"

#include <algorithm>
#include <cstdio>

namespace murmur::monitor {

void TrafficMeter::record(int robot, const std::string& topic, std::uint32_t bytes, double now_s) {
  Stream& s = streams_[{robot, topic}];
  ++s.totals.samples;
  s.totals.bytes += bytes;
  s.window.emplace_back(now_s, bytes);
}

StreamRates TrafficMeter::rates(Stream& stream, double now_s) {
  while (!stream.window.empty() && stream.window.front().first < now_s - config_.window_s) stream.window.pop_front();
  StreamRates r;
  for (const auto& [t, bytes] : stream.window) {
    r.samples_per_s += 1.0;
    r.bytes_per_s += bytes;
  }
  r.samples_per_s /= config_.window_s;
  r.bytes_per_s /= config_.window_s;
  return r;
}

std::vector<TrafficRow> TrafficMeter::rows(double now_s) {
  std::vector<TrafficRow> out;
  for (auto& [key, stream] : streams_) out.push_back({key.first, key.second, stream.totals, rates(stream, now_s)});
  return out;
}

std::vector<TrafficRow> TrafficMeter::totalsByTopic(double now_s) {
  std::map<std::string, TrafficRow> sums;
  for (const TrafficRow& row : rows(now_s)) {
    TrafficRow& sum = sums.try_emplace(row.topic, TrafficRow{0, row.topic, {}, {}}).first->second;
    sum.totals.samples += row.totals.samples;
    sum.totals.bytes += row.totals.bytes;
    sum.rates.samples_per_s += row.rates.samples_per_s;
    sum.rates.bytes_per_s += row.rates.bytes_per_s;
  }
  std::vector<TrafficRow> out;
  for (auto& [topic, row] : sums) out.push_back(row);
  return out;
}

StreamTotals TrafficMeter::totals(int robot, const std::string& topic) const {
  auto it = streams_.find({robot, topic});
  return it == streams_.end() ? StreamTotals{} : it->second.totals;
}

bool isMapDeltaPart(const std::string& kind) { return kind == kComponentsKind || kind == kSupportsKind; }

std::string formatTrafficTable(const std::vector<TrafficRow>& rows, double sim_s) {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "sim %7.1f s | %-6s %-14s %10s %10s %12s %12s\n", sim_s, "robot", "topic", "samples/s",
                "kB/s", "samples", "kB");
  out += line;
  double total_rate = 0.0, total_sps = 0.0;
  std::uint64_t total_samples = 0, total_bytes = 0;
  for (const TrafficRow& r : rows) {
    std::snprintf(line, sizeof line, "%14s | %-6d %-14s %10.1f %10.2f %12llu %12.1f\n", "", r.robot, r.topic.c_str(),
                  r.rates.samples_per_s, r.rates.bytes_per_s / 1000.0, static_cast<unsigned long long>(r.totals.samples),
                  static_cast<double>(r.totals.bytes) / 1000.0);
    out += line;
    if (isMapDeltaPart(r.topic)) continue;  // already in its MapDelta's row
    total_rate += r.rates.bytes_per_s;
    total_sps += r.rates.samples_per_s;
    total_samples += r.totals.samples;
    total_bytes += r.totals.bytes;
  }
  std::snprintf(line, sizeof line, "%14s | %-6s %-14s %10.1f %10.2f %12llu %12.1f\n", "", "total", "", total_sps,
                total_rate / 1000.0, static_cast<unsigned long long>(total_samples), static_cast<double>(total_bytes) / 1000.0);
  out += line;
  return out;
}

}  // namespace murmur::monitor

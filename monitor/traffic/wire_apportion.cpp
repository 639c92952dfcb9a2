#include "monitor/traffic/wire_apportion.h"

#include <algorithm>

namespace murmur::monitor {

WireByKind WireApportioner::apportion(double total_bytes, const std::map<std::string, KindLoad>& loads) const {
  WireByKind out;
  double estimate = 0.0;
  for (const auto& [kind, load] : loads) {
    const double bytes = std::max(0.0, load.copies) * (load.payload_bytes + load.samples * config_.per_sample_overhead_bytes);
    out.kinds[kind] = bytes;
    estimate += bytes;
  }
  const double budget = std::max(0.0, total_bytes);
  if (estimate > budget) {
    out.scale = estimate > 0.0 ? budget / estimate : 1.0;
    for (auto& [kind, bytes] : out.kinds) bytes *= out.scale;
    estimate = budget;
  }
  out.protocol = std::max(0.0, total_bytes - estimate);
  return out;
}

}  // namespace murmur::monitor

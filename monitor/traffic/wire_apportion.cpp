#include "monitor/traffic/wire_apportion.h"

#include <algorithm>

#include "monitor/traffic/traffic_meter.h"

namespace murmur::monitor {

std::pair<KindLoad, KindLoad> splitMapDeltaLoad(const KindLoad& map_delta, double components_payload_bytes,
                                                double supports_payload_bytes) {
  const double parts = std::max(0.0, components_payload_bytes) + std::max(0.0, supports_payload_bytes);
  const double share = parts > 0.0 ? std::max(0.0, components_payload_bytes) / parts : 1.0;
  KindLoad components{map_delta.samples * share, std::max(0.0, components_payload_bytes), map_delta.copies};
  KindLoad supports{map_delta.samples - components.samples, std::max(0.0, supports_payload_bytes), map_delta.copies};
  return {components, supports};
}

double kindBytes(const WireByKind& wire, const std::string& kind) {
  if (kind == "protocol") return wire.protocol;
  auto it = wire.kinds.find(kind);
  if (it != wire.kinds.end()) return it->second;
  if (kind == "map_delta") return kindBytes(wire, kComponentsKind) + kindBytes(wire, kSupportsKind);
  return 0.0;
}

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

#pragma once

#include <map>
#include <string>
#include <utility>

#include "common/config/config_issues.h"

namespace murmur::monitor {

/// What one kind of a robot's samples put on its writers (cumulative, or per second).
struct KindLoad {
  double samples = 0.0;
  double payload_bytes = 0.0;   ///< CDR bytes
  double copies = 1.0;          ///< datagram copies of each sample (unicast: one per reader participant)
};

/// A robot's wire bytes split by kind.
struct WireByKind {
  std::map<std::string, double> kinds;  ///< estimated bytes (or bytes/s) per kind, same keys as the loads
  double protocol = 0.0;        ///< the rest: discovery, heartbeats, acknacks, resends (measured total - kinds)
  double scale = 1.0;           ///< < 1 when the estimate exceeded the bytes measured and was scaled down
};

/// The MapDelta load split into the components and supports kinds: each part's payload as
/// measured, the samples (hence their per-sample RTPS overhead) in proportion to the parts'
/// payload, so that the two add up to the MapDelta load exactly (first: components).
std::pair<KindLoad, KindLoad> splitMapDeltaLoad(const KindLoad& map_delta, double components_payload_bytes,
                                                double supports_payload_bytes);

/// One kind's bytes of a split: "protocol" the rest, a kind apportioned its own, "map_delta"
/// when apportioned as its parts components + supports, else 0.
double kindBytes(const WireByKind& wire, const std::string& kind);

/// Splits a robot's measured RTPS bytes (Fast DDS RTPS_SENT, per participant and locator, not
/// per writer) into kinds: each kind is estimated as copies x (payload + samples x per-sample
/// RTPS overhead), scaled down to the bytes measured if it exceeds them; protocol is whatever
/// remains of the measured total. Pure (docs/monitor.md, "Wire per kind").
class WireApportioner {
 public:
  struct Config {
    double per_sample_overhead_bytes = 56.0;  ///< RTPS header 20 + INFO_TS 12 + DATA header 24 (RTPS 2.3, 8.3.3, 8.3.7)

    template <class V>
    void visitFields(V& v) {
      v("per_sample_overhead_bytes", per_sample_overhead_bytes);
    }
    void validate(murmur::config::Issues& issues) const {
      issues.check(per_sample_overhead_bytes >= 0.0, "per_sample_overhead_bytes", "must be >= 0");
    }
  };

  WireApportioner() = default;
  explicit WireApportioner(Config config) : config_(config) {}

  /// `total_bytes`: measured, every destination (cumulative bytes, or bytes/s).
  WireByKind apportion(double total_bytes, const std::map<std::string, KindLoad>& loads) const;

 private:
  Config config_;
};

}  // namespace murmur::monitor

#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>

#include "common/config/config_issues.h"

namespace murmur::sharing {

/// Who sent a received TEAM sample: the 12-byte RTPS GUID prefix of the writer's participant
/// (not the robot id in the payload, which the sender chooses).
using SenderKey = std::array<std::uint8_t, 12>;

/// Why a received sample was not admitted.
enum class IngestVerdict { kAccepted, kOverRate, kTooLarge, kTooManySenders };

/// YAML/log spellings of IngestVerdict.
constexpr std::array<std::pair<IngestVerdict, const char*>, 4> enumNames(IngestVerdict) {
  return {{{IngestVerdict::kAccepted, "accepted"},
           {IngestVerdict::kOverRate, "over_rate"},
           {IngestVerdict::kTooLarge, "too_large"},
           {IngestVerdict::kTooManySenders, "too_many_senders"}}};
}

/// What one sender got through and what was dropped, by reason.
struct IngestCounts {
  std::uint64_t accepted_samples = 0;
  std::uint64_t accepted_bytes = 0;
  std::uint64_t over_rate_samples = 0;  ///< dropped: the sender's byte budget was spent
  std::uint64_t over_rate_bytes = 0;
  std::uint64_t too_large_samples = 0;  ///< dropped: one sample above max_sample_bytes
  std::uint16_t claimed_robot = 0;      ///< robot id in the sender's last sample (for logs; untrusted)
};

/// Per-sender admission of received TEAM samples against a flooding teammate: a
/// token bucket of accepted bytes per sender (rate bytes_per_s, depth burst_bytes), a cap on
/// one sample's size and on the number of senders tracked. Pure: time is passed in. Not
/// thread-safe (the bus guards it).
class IngestLimiter {
 public:
  struct Config {
    /// Sustained accepted bytes per second per sender. A robot of the default run sends a few
    /// kB/s on TEAM (docs/benchmarks/network.md); catch-up re-sends are bounded by the burst.
    double bytes_per_s = 1.0e6;
    /// Bucket depth: bytes a sender may deliver at once (a whole-store catch-up re-send).
    double burst_bytes = 8.0e6;
    /// Largest sample accepted, bytes (CDR payload).
    std::uint32_t max_sample_bytes = 4u << 20;
    /// Distinct senders tracked; samples of further senders are dropped (a team plus restarts).
    std::size_t max_senders = 256;

    template <class V>
    void visitFields(V& v) {
      v("bytes_per_s", bytes_per_s);
      v("burst_bytes", burst_bytes);
      v("max_sample_bytes", max_sample_bytes);
      v("max_senders", max_senders);
    }
    void validate(config::Issues& issues) const {
      issues.check(bytes_per_s > 0.0, "bytes_per_s", "must be > 0");
      issues.check(burst_bytes >= static_cast<double>(max_sample_bytes), "burst_bytes", "must be >= max_sample_bytes (else large samples never pass)");
      issues.check(max_sample_bytes >= 1024, "max_sample_bytes", "must be >= 1024");
      issues.check(max_senders >= 1, "max_senders", "must be >= 1");
    }
  };

  /// A limiter with full buckets for every new sender.
  explicit IngestLimiter(const Config& config) : config_(config) {}

  /// Decides on one sample of `bytes` from `sender` received at `now_s` (any monotonic
  /// clock, seconds) and counts it. `claimed_robot` is only recorded.
  IngestVerdict admit(const SenderKey& sender, std::uint32_t bytes, double now_s, std::uint16_t claimed_robot = 0) {
    auto it = senders_.find(sender);
    if (it == senders_.end()) {
      if (senders_.size() >= config_.max_senders) {
        ++unknown_dropped_;
        return IngestVerdict::kTooManySenders;
      }
      it = senders_.emplace(sender, Sender{config_.burst_bytes, now_s, {}}).first;
    }
    Sender& s = it->second;
    s.counts.claimed_robot = claimed_robot;
    s.tokens = std::min(config_.burst_bytes, s.tokens + std::max(0.0, now_s - s.last_s) * config_.bytes_per_s);
    s.last_s = std::max(s.last_s, now_s);
    if (bytes > config_.max_sample_bytes) {
      ++s.counts.too_large_samples;
      return IngestVerdict::kTooLarge;
    }
    if (static_cast<double>(bytes) > s.tokens) {
      ++s.counts.over_rate_samples;
      s.counts.over_rate_bytes += bytes;
      return IngestVerdict::kOverRate;
    }
    s.tokens -= static_cast<double>(bytes);
    ++s.counts.accepted_samples;
    s.counts.accepted_bytes += bytes;
    return IngestVerdict::kAccepted;
  }

  /// Counts per sender seen so far.
  std::map<SenderKey, IngestCounts> counts() const {
    std::map<SenderKey, IngestCounts> out;
    for (const auto& [key, s] : senders_) out.emplace(key, s.counts);
    return out;
  }
  /// Samples dropped because max_senders were already tracked.
  std::uint64_t untrackedDropped() const { return unknown_dropped_; }
  const Config& config() const { return config_; }

 private:
  struct Sender {
    double tokens;
    double last_s;
    IngestCounts counts;
  };

  Config config_;
  std::map<SenderKey, Sender> senders_;
  std::uint64_t unknown_dropped_ = 0;
};

}  // namespace murmur::sharing

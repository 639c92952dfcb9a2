#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <queue>
#include <random>
#include <vector>

#include "common/config/config_issues.h"

namespace murmur::netns {

/// Holds packets for delay_ms +- jitter_ms (uniform) and releases them in release-time
/// order (jitter may reorder, as netem does). Bounded: a full line drops the new packet.
/// Pure: time is passed in. Not thread-safe.
class DelayLine {
 public:
  struct Config {
    double delay_ms = 0.0;                    ///< mean one-way delay
    double jitter_ms = 0.0;                   ///< half-width of the uniform spread, <= delay_ms
    std::size_t max_packets = 20000;          ///< packets held at most
    std::size_t max_bytes = 32u << 20;        ///< bytes held at most
    std::uint64_t seed = 1;                   ///< jitter draws

    template <class V>
    void visitFields(V& v) {
      v("delay_ms", delay_ms);
      v("jitter_ms", jitter_ms);
      v("max_packets", max_packets);
      v("max_bytes", max_bytes);
      v("seed", seed);
    }
    void validate(config::Issues& issues) const;
  };

  /// What happened to a pushed packet.
  enum class PushStatus { kQueued, kDroppedFull };

  /// Counters since construction.
  struct Stats {
    std::uint64_t queued = 0;
    std::uint64_t released = 0;
    std::uint64_t dropped_full = 0;
  };

  explicit DelayLine(Config config);

  /// Takes a packet that arrived at `now_s` (any monotonic seconds).
  PushStatus push(std::vector<std::uint8_t> packet, double now_s);
  /// When the next packet is due, or nullopt if none is held.
  std::optional<double> nextRelease_s() const;
  /// Removes and returns every packet due at `now_s`, earliest first.
  std::vector<std::vector<std::uint8_t>> popDue(double now_s);

  std::size_t packets() const { return heap_.size(); }
  std::size_t bytes() const { return bytes_; }
  const Stats& stats() const { return stats_; }

 private:
  struct Held {
    double release_s;
    std::uint64_t order;  ///< arrival order breaks ties: equal delays keep FIFO order
    std::vector<std::uint8_t> packet;
  };
  struct Later {
    bool operator()(const Held& a, const Held& b) const {
      return a.release_s != b.release_s ? a.release_s > b.release_s : a.order > b.order;
    }
  };

  Config config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> spread_;
  std::priority_queue<Held, std::vector<Held>, Later> heap_;
  std::size_t bytes_ = 0;
  std::uint64_t next_order_ = 0;
  Stats stats_;
};

}  // namespace murmur::netns

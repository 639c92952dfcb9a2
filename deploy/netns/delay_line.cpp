#include "deploy/netns/delay_line.h"

#include <algorithm>
#include <cmath>

namespace murmur::netns {

void DelayLine::Config::validate(config::Issues& issues) const {
  issues.check(std::isfinite(delay_ms) && delay_ms >= 0.0, "delay_ms", "must be >= 0");
  issues.check(std::isfinite(jitter_ms) && jitter_ms >= 0.0 && jitter_ms <= delay_ms, "jitter_ms", "must be in 0..delay_ms");
  issues.check(max_packets >= 1, "max_packets", "must be >= 1");
  issues.check(max_bytes >= 2048, "max_bytes", "must be >= 2048");
}

DelayLine::DelayLine(Config config) : config_(config), rng_(config.seed), spread_(-config.jitter_ms, config.jitter_ms) {}

DelayLine::PushStatus DelayLine::push(std::vector<std::uint8_t> packet, double now_s) {
  if (heap_.size() >= config_.max_packets || bytes_ + packet.size() > config_.max_bytes) {
    ++stats_.dropped_full;
    return PushStatus::kDroppedFull;
  }
  const double delay_ms = std::max(0.0, config_.delay_ms + (config_.jitter_ms > 0.0 ? spread_(rng_) : 0.0));
  bytes_ += packet.size();
  heap_.push({now_s + delay_ms * 1e-3, next_order_++, std::move(packet)});
  ++stats_.queued;
  return PushStatus::kQueued;
}

std::optional<double> DelayLine::nextRelease_s() const {
  if (heap_.empty()) return std::nullopt;
  return heap_.top().release_s;
}

std::vector<std::vector<std::uint8_t>> DelayLine::popDue(double now_s) {
  std::vector<std::vector<std::uint8_t>> due;
  while (!heap_.empty() && heap_.top().release_s <= now_s) {
    // Moving the packet out of top() right before pop(): pop_heap moves that element to the
    // back and drops it without comparing it again.
    Held held = std::move(const_cast<Held&>(heap_.top()));
    heap_.pop();
    bytes_ -= held.packet.size();
    due.push_back(std::move(held.packet));
    ++stats_.released;
  }
  return due;
}

}  // namespace murmur::netns

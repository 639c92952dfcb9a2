#include "robot_agent/fulldata/point_outbox.h"

#include <algorithm>

namespace murmur::fulldata {

PointOutbox::PointOutbox(const Config& config, double link_bytes_per_s)
    : config_(config), rate_bytes_per_s_(link_bytes_per_s > 0.0 ? link_bytes_per_s * config.link_share : 0.0) {
  tokens_ = rate_bytes_per_s_ * config_.burst_s;
}

void PointOutbox::push(PointBatch batch) {
  pending_bytes_ += batch.payloadBytes();
  queue_.push_back(std::move(batch));
  while (static_cast<int>(queue_.size()) > config_.max_queued) {
    pending_bytes_ -= queue_.front().payloadBytes();
    queue_.pop_front();
    ++dropped_;
  }
}

std::optional<PointBatch> PointOutbox::next(double now_s) {
  if (queue_.empty()) return std::nullopt;
  if (rate_bytes_per_s_ > 0.0) {
    const double depth = rate_bytes_per_s_ * config_.burst_s;
    if (last_s_ >= 0.0 && now_s > last_s_) tokens_ = std::min(depth, tokens_ + (now_s - last_s_) * rate_bytes_per_s_);
    last_s_ = std::max(last_s_, now_s);
    const double need = static_cast<double>(queue_.front().payloadBytes());
    // A batch larger than the bucket goes once the bucket is full (it would never fit).
    if (tokens_ < std::min(need, depth)) return std::nullopt;
    tokens_ -= need;
  }
  PointBatch out = std::move(queue_.front());
  queue_.pop_front();
  pending_bytes_ -= out.payloadBytes();
  return out;
}

}  // namespace murmur::fulldata

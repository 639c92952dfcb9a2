#include "monitor/app/frame_backlog.h"

#include <algorithm>

namespace murmur::monitor {

FrameBacklog::FrameBacklog(EvaluationGrid& grid, ExplorationMetrics& metrics, Config config, CoverageMetrics* coverage)
    : grid_(grid), metrics_(metrics), config_(config), coverage_(coverage) {}

void FrameBacklog::push(dds::SensorFrame frame) {
  const std::uint64_t n = received_[frame.robot]++;
  if (config_.frame_stride > 1 && n % static_cast<std::uint64_t>(config_.frame_stride) != 0) {
    ++skipped_;
    return;
  }
  queue_.push_back(std::move(frame));
  if (queue_.size() > std::max<std::size_t>(1, config_.capacity)) {
    queue_.pop_front();
    ++dropped_;
  }
}

std::size_t FrameBacklog::evaluate(const std::function<bool()>& keep_going) {
  std::size_t done = 0;
  double latest_s = 0.0;
  while (!queue_.empty() && keep_going()) {
    const dds::SensorFrame& f = queue_.front();
    grid_.integrate(f.image());
    if (coverage_ != nullptr) coverage_->addKnownCells(grid_.newlyKnownCells());
    latest_s = std::max(latest_s, static_cast<double>(f.stamp_ns) * 1e-9);
    queue_.pop_front();
    ++done;
  }
  evaluated_ += done;
  if (done > 0) {
    metrics_.add(latest_s, grid_.entropyBits(), grid_.entropyReductionBits());
    if (coverage_ != nullptr) coverage_->endBatch(latest_s);
  }
  return done;
}

void FrameBacklog::dropAll() {
  dropped_ += queue_.size();
  queue_.clear();
}

}  // namespace murmur::monitor

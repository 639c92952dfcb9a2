#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>

#include "common/config/config_issues.h"
#include "common/dds/depth_frame_conversion.h"
#include "monitor/evaluation/coverage_metrics.h"
#include "monitor/evaluation/evaluation_grid.h"
#include "monitor/evaluation/exploration_metrics.h"

namespace murmur::monitor {

/// The depth frames waiting for the evaluation grid: a bounded queue (the oldest frame is
/// dropped when full), an optional reduced evaluation rate (every n-th frame of each robot) and
/// evaluation in slices the caller bounds, so the live views stay responsive. Pure: the caller
/// decides how long a slice runs. Not thread-safe.
class FrameBacklog {
 public:
  struct Config {
    std::size_t capacity = 256;  ///< frames held over all robots
    int frame_stride = 1;        ///< evaluate every n-th frame of each robot; the others are skipped (counted)
  };

  /// Evaluates into `grid` and records the entropy series in `metrics` and, when given, the cells
  /// each frame made known and a sample per batch in `coverage` (all outlive this).
  FrameBacklog(EvaluationGrid& grid, ExplorationMetrics& metrics, Config config, CoverageMetrics* coverage = nullptr);

  /// Queues a frame (or skips it under the reduced rate; drops the oldest if full).
  void push(dds::SensorFrame frame);
  /// Evaluates queued frames, oldest first, while `keep_going()` is true (asked before each
  /// frame); stamps the entropy (and coverage) sample with the latest frame's simulated time.
  /// Returns frames done.
  std::size_t evaluate(const std::function<bool()>& keep_going);
  /// Drops every queued frame (counted as dropped).
  void dropAll();

  std::size_t pending() const { return queue_.size(); }
  std::uint64_t evaluated() const { return evaluated_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t skipped() const { return skipped_; }

 private:
  EvaluationGrid& grid_;
  ExplorationMetrics& metrics_;
  Config config_;
  CoverageMetrics* coverage_;  ///< null: no coverage
  std::deque<dds::SensorFrame> queue_;
  std::map<int, std::uint64_t> received_;  ///< frames seen per robot (for the stride)
  std::uint64_t evaluated_ = 0, dropped_ = 0, skipped_ = 0;
};

}  // namespace murmur::monitor

#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "common/config/config_issues.h"
#include "monitor/evaluation/exploration_metrics.h"
#include "monitor/evaluation/reachable_volume.h"

namespace murmur::monitor {

/// One point of the coverage series.
struct CoverageSample {
  double sim_s = 0.0;              ///< simulated time, seconds
  std::size_t observed_cells = 0;  ///< reachable cells known to the evaluation grid
};

/// Coverage of the reachable volume at the end of a run (summary.json's "coverage" object).
struct CoverageSummary {
  double reachable_m3 = 0.0;
  double observed_m3 = 0.0;
  double reachable_fraction = 0.0;       ///< observed / reachable (0 when nothing is reachable)
  std::vector<LevelTime> time_to_level;  ///< one per configured level, in order
};

/// Ground-truth coverage: the share of the reachable volume (ReachableVolume) whose cells the
/// evaluation grid knows, free or occupied, over simulated time. Counted incrementally from the
/// cells each frame made known (EvaluationGrid::newlyKnownCells), so a sample costs nothing. The
/// reachable set may arrive late (computed in the background): until then the new cells of each
/// batch are held (4 bytes a cell) and counted, each batch at its own time, when it comes. Pure;
/// not thread-safe.
class CoverageMetrics {
 public:
  struct Config {
    bool enabled = true;                  ///< compute the reachable volume and the coverage
    std::vector<double> levels{0.5, 0.9};  ///< fractions of the reachable volume reported as times to reach them
    double max_wait_s = 10.0;              ///< at the end of a run, wait this long (wall) for a reachable set still computing

    template <class V>
    void visitFields(V& v) {
      v("enabled", enabled); v("levels", levels); v("max_wait_s", max_wait_s);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// Empty series with the default config.
  CoverageMetrics();
  /// Empty series.
  explicit CoverageMetrics(const Config& config);

  /// Counts (or holds, before setReachable) the cells one integrated frame made known, given as
  /// lattice indices, each cell at most once over the run.
  void addKnownCells(std::span<const std::uint32_t> cells);
  /// Closes a batch of frames at simulated time sim_s with a sample (held before setReachable). A
  /// time earlier than the last batch's is taken as the last batch's time.
  void endBatch(double sim_s);
  /// Installs the reachable set (once; computed on the evaluation grid's lattice) and counts the
  /// held cells, a sample per held batch at its time.
  void setReachable(ReachableVolume volume);

  /// True once the reachable set is installed.
  bool ready() const { return reachable_.has_value(); }
  /// The reachable set, null before setReachable.
  const ReachableVolume* reachable() const { return reachable_ ? &*reachable_ : nullptr; }
  /// Reachable cells known to the evaluation grid.
  std::size_t observedCells() const { return observed_cells_; }
  /// Cells held for counting (before the set is installed).
  std::size_t heldCells() const { return held_cells_.size(); }
  /// Reachable volume, m3 (0 before setReachable).
  double reachable_m3() const { return reachable_ ? reachable_->volume_m3() : 0.0; }
  /// Observed part of it, m3.
  double observed_m3() const;
  /// observed / reachable; 0 while nothing is reachable.
  double fraction() const { return fractionOf(observed_cells_); }
  /// The series so far (empty before setReachable), in time order.
  const std::vector<CoverageSample>& samples() const { return samples_; }
  /// First time the fraction reaches `level`, linearly interpolated between the samples around the
  /// crossing; empty if never reached.
  std::optional<double> timeToFraction(double level) const;
  /// CSV with header "time_s,reachable_m3,observed_m3,reachable_fraction", one row per sample
  /// (time_s is simulated).
  std::string csv() const;
  /// The end-of-run numbers; empty before setReachable.
  std::optional<CoverageSummary> summary() const;
  /// The config it was made with.
  const Config& config() const { return config_; }

 private:
  double fractionOf(std::size_t cells) const;
  void count(std::span<const std::uint32_t> cells);

  Config config_;
  std::optional<ReachableVolume> reachable_;
  std::size_t observed_cells_ = 0;
  std::vector<CoverageSample> samples_;
  double last_batch_s_ = 0.0;
  std::vector<std::uint32_t> held_cells_;                     // before the set: every newly known cell
  std::vector<std::pair<double, std::size_t>> held_batches_;  // (sim_s, end of the batch in held_cells_)
};

}  // namespace murmur::monitor

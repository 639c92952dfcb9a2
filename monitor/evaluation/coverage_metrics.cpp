#include "monitor/evaluation/coverage_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace murmur::monitor {

void CoverageMetrics::Config::validate(murmur::config::Issues& issues) const {
  for (const double level : levels) issues.check(level > 0.0 && level <= 1.0, "levels", "each level must be in (0, 1]");
  issues.check(max_wait_s >= 0.0 && std::isfinite(max_wait_s), "max_wait_s", "must be >= 0");
}

CoverageMetrics::CoverageMetrics() : CoverageMetrics(Config{}) {}

CoverageMetrics::CoverageMetrics(const Config& config) : config_(config) {}

void CoverageMetrics::count(std::span<const std::uint32_t> cells) {
  for (const std::uint32_t cell : cells)
    if (reachable_->contains(cell)) ++observed_cells_;
}

void CoverageMetrics::addKnownCells(std::span<const std::uint32_t> cells) {
  if (reachable_) count(cells);
  else held_cells_.insert(held_cells_.end(), cells.begin(), cells.end());
}

void CoverageMetrics::endBatch(double sim_s) {
  last_batch_s_ = std::max(last_batch_s_, sim_s);
  if (reachable_) samples_.push_back({last_batch_s_, observed_cells_});
  else held_batches_.emplace_back(last_batch_s_, held_cells_.size());
}

void CoverageMetrics::setReachable(ReachableVolume volume) {
  reachable_ = std::move(volume);
  observed_cells_ = 0;
  samples_.clear();
  const std::span<const std::uint32_t> held(held_cells_);
  std::size_t begin = 0;
  for (const auto& [sim_s, end] : held_batches_) {
    count(held.subspan(begin, end - begin));
    samples_.push_back({sim_s, observed_cells_});
    begin = end;
  }
  count(held.subspan(begin));  // cells of a batch not closed yet: its sample comes with endBatch
  held_cells_ = {};
  held_batches_ = {};
}

double CoverageMetrics::observed_m3() const {
  return reachable_ ? static_cast<double>(observed_cells_) * reachable_->lattice().cellVolume_m3() : 0.0;
}

double CoverageMetrics::fractionOf(std::size_t cells) const {
  if (!reachable_ || reachable_->cellCount() == 0) return 0.0;
  return static_cast<double>(cells) / static_cast<double>(reachable_->cellCount());
}

std::optional<double> CoverageMetrics::timeToFraction(double level) const {
  if (!reachable_ || reachable_->cellCount() == 0) return std::nullopt;
  const double target = level * static_cast<double>(reachable_->cellCount());
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const CoverageSample& s = samples_[i];
    const auto cells = static_cast<double>(s.observed_cells);
    if (cells < target) continue;
    if (i == 0) return s.sim_s;
    const CoverageSample& p = samples_[i - 1];
    // p is below the target and s at or above it, so the denominator is positive.
    const double w = (target - static_cast<double>(p.observed_cells)) / (cells - static_cast<double>(p.observed_cells));
    return p.sim_s + w * (s.sim_s - p.sim_s);
  }
  return std::nullopt;
}

std::string CoverageMetrics::csv() const {
  std::string out = "time_s,reachable_m3,observed_m3,reachable_fraction\n";
  if (!reachable_) return out;
  const double cell_m3 = reachable_->lattice().cellVolume_m3();
  char line[160];
  for (const CoverageSample& s : samples_) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.6f\n", s.sim_s, reachable_m3(), static_cast<double>(s.observed_cells) * cell_m3,
                  fractionOf(s.observed_cells));
    out += line;
  }
  return out;
}

std::optional<CoverageSummary> CoverageMetrics::summary() const {
  if (!reachable_) return std::nullopt;
  CoverageSummary s;
  s.reachable_m3 = reachable_m3();
  s.observed_m3 = observed_m3();
  s.reachable_fraction = fraction();
  for (const double level : config_.levels) s.time_to_level.push_back({level, timeToFraction(level)});
  return s;
}

}  // namespace murmur::monitor

#include "robot_agent/mapping/update/novelty_filter.h"

#include <cassert>
#include <cmath>

namespace murmur::mapping {

void NoveltyFilter::Config::validate(config::Issues& issues) const {
  issues.check(threshold_bits >= 0.0F && std::isfinite(threshold_bits), "threshold_bits", "must be >= 0");
  issues.check(free_space_threshold_bits >= 0.0F && std::isfinite(free_space_threshold_bits),
               "free_space_threshold_bits", "must be >= 0");
}

NoveltyFilter::NoveltyFilter() : NoveltyFilter(Config{}) {}

NoveltyFilter::NoveltyFilter(const Config& config) : config_(config) {
  [[maybe_unused]] config::Issues issues;
  config.validate(issues);
  assert(issues.empty() && "invalid NoveltyFilter::Config");
}

void NoveltyFilter::add(const BeamEntropyChange& change, std::size_t i, Result& result) const {
  result.total_bits += change.total_bits;
  if (change.total_bits < config_.threshold_bits) return;
  result.novel.push_back(static_cast<std::uint32_t>(i));
  result.free_space.push_back(change.free_space_bits >= config_.free_space_threshold_bits ? 1 : 0);
}

NoveltyFilter::Result NoveltyFilter::evaluate(const OccupancyGrid& grid, const BeamBatch& beams) const {
  assert(beams.in_range.size() == beams.ends_W.size());
  Result result;
  for (std::size_t i = 0; i < beams.ends_W.size(); ++i)
    add(grid.beamEntropyChange(beams.origin_W, beams.ends_W[i], beams.in_range[i] != 0), i, result);
  return result;
}

NoveltyFilter::Result NoveltyFilter::select(std::span<const BeamEntropyChange> changes) const {
  Result result;
  for (std::size_t i = 0; i < changes.size(); ++i) add(changes[i], i, result);
  return result;
}

}  // namespace murmur::mapping

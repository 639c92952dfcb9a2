#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/config/config_issues.h"
#include "robot_agent/mapping/grid/beam_batch.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"

namespace murmur::mapping {

/// Point novelty (Sec. IV-B2): the entropy reduction a point's beam alone would cause in the
/// local grid, beams independent (an overestimate, as the paper notes). The grid is only read.
class NoveltyFilter {
 public:
  /// Parameters, with working defaults (docs/mapping.md).
  struct Config {
    float threshold_bits = 0.4F;              ///< points whose beam reduces entropy less are dropped (docs/mapping.md)
    float free_space_threshold_bits = 0.15F;  ///< a novel beam "carries free space" above this on its free cells

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("threshold_bits", threshold_bits);
      v("free_space_threshold_bits", free_space_threshold_bits);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const;
  };

  /// The novel subset of a frame.
  struct Result {
    std::vector<std::uint32_t> novel;       ///< indices into the batch, ascending
    std::vector<std::uint8_t> free_space;   ///< per novel point: 1 if its free-space part is novel
    double total_bits = 0.0;                ///< sum of the novelty of all points (signed)
  };

  /// A filter with the default config.
  NoveltyFilter();
  /// Asserts a valid config.
  explicit NoveltyFilter(const Config& config);

  /// Novelty of every beam of `beams` against the current `grid` (call before integrating it).
  Result evaluate(const OccupancyGrid& grid, const BeamBatch& beams) const;
  /// The same result from the beams' changes already measured against the pre-frame grid
  /// (OccupancyGrid::integrateWithChanges), one per beam in batch order.
  Result select(std::span<const BeamEntropyChange> changes) const;

 private:
  void add(const BeamEntropyChange& change, std::size_t i, Result& result) const;

  Config config_;
};

}  // namespace murmur::mapping

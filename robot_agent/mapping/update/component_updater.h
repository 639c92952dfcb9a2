#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/config/config_issues.h"
#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/grid/beam_batch.h"

namespace murmur::mapping {

/// Component updating (Sec. IV-B3): novel points that existing components already model
/// raise those components' supports instead of spawning new ones.
class ComponentUpdater {
 public:
  /// Parameters, with working defaults (docs/mapping.md).
  struct Config {
    float d_ll = 9.0F;   ///< squared Mahalanobis gate (3 sigma; chi^2_3 mass 0.97); <= store sigma_extent^2
    float d_s_m = 0.5F;  ///< free-space beams match only components seen from within this distance

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("d_ll", d_ll);
      v("d_s_m", d_s_m);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const;
  };

  /// What a frame's points add to the components that model them.
  struct Result {
    std::vector<SupportIncrement> raised;  ///< support each matched component gains, ascending id
    std::vector<std::uint32_t> unmatched;  ///< batch indices left for EM, ascending
    std::size_t matched_points = 0;        ///< novel points absorbed by existing components
  };

  /// An updater with the default config.
  ComponentUpdater();
  /// Asserts a valid config.
  explicit ComponentUpdater(const Config& config);

  /// Matches the novel points `novel` of `beams` (with their free-space flags, as from
  /// NoveltyFilter) against `store` and returns the fractional supports they add (the store is
  /// not changed: its owner applies them). A point matches the
  /// components k of its kind (in range or not) with d_nk = (z-mu_k)^T Sigma_k^-1 (z-mu_k) < d_ll,
  /// and each gets d_nk^-1 / sum_i d_ni^-1; all points are matched against the store as it was
  /// on entry (order-independent). Non-finite points are dropped (neither matched nor returned).
  /// Asserts d_ll <= store sigma_extent^2 (the index's reach).
  Result match(const BeamBatch& beams, std::span<const std::uint32_t> novel, std::span<const std::uint8_t> free_space,
               const GmmStore& store) const;

 private:
  Config config_;
};

}  // namespace murmur::mapping

#pragma once

#include <span>
#include <vector>

#include "common/config/config_issues.h"

namespace murmur::planning {

/// Cauchy-Schwarz quadratic mutual information between one range beam and the cells it
/// crosses (Charrow et al., ICRA 2015), with Gaussian range noise. The formula and its
/// derivation are in docs/planning.md. Holds scratch buffers: not thread-safe, one per thread.
class BeamCsqmi {
 public:
  struct Config {
    double range_noise_sigma_m = 0.05;  ///< standard deviation of the range reading
    double kernel_cutoff_sigmas = 4.0;  ///< pairs of events farther apart than this x sqrt(2) sigma are ignored
    /// Read the kernel from a table (linear interpolation, absolute error below 1e-5) instead
    /// of calling std::exp; only used for cutoffs up to kTabulatedUpToSigmas.
    bool tabulated_kernel = true;
    static constexpr double kTabulatedUpToSigmas = 8.0;

    template <class V>
    void visitFields(V& v) {
      v("range_noise_sigma_m", range_noise_sigma_m);
      v("kernel_cutoff_sigmas", kernel_cutoff_sigmas);
      v("tabulated_kernel", tabulated_kernel);
    }
    void validate(config::Issues& issues) const;
  };

  /// A beam evaluator with a valid Config.
  explicit BeamCsqmi(Config config);

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// I_CS in nats of a beam crossing cells at non-decreasing ranges `ranges_m` with occupancy
  /// probabilities `occupancy` (same length), the no-return event at `max_range_m` (>= every
  /// range). Cells with occupancy exactly 0 may be left out: they change nothing.
  double evaluate(std::span<const double> ranges_m, std::span<const double> occupancy, double max_range_m);

 private:
  /// g(d) / g(0) = exp(-d^2 / (4 sigma^2)) for 0 <= d <= cutoff_m_.
  double kernel(double d_m) const;

  Config config_;
  double inv_four_sigma2_ = 0.0;
  double cutoff_m_ = 0.0;
  std::vector<double> table_;  // exp(-u) at u = k / table_scale_, k = 0..size-1; empty: std::exp
  double table_scale_ = 0.0;
  std::vector<double> range_, p_, w_;
};

}  // namespace murmur::planning

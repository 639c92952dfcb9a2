#include "robot_agent/planning/beam_csqmi.h"

#include <cassert>
#include <cmath>

namespace murmur::planning {

void BeamCsqmi::Config::validate(config::Issues& issues) const {
  issues.check(range_noise_sigma_m > 0.0, "range_noise_sigma_m", "must be > 0");
  issues.check(kernel_cutoff_sigmas > 0.0, "kernel_cutoff_sigmas", "must be > 0");
}

BeamCsqmi::BeamCsqmi(Config config)
    : config_(config),
      inv_four_sigma2_(1.0 / (4.0 * config.range_noise_sigma_m * config.range_noise_sigma_m)),
      cutoff_m_(config.kernel_cutoff_sigmas * std::sqrt(2.0) * config.range_noise_sigma_m) {
  if (!config.tabulated_kernel || config.kernel_cutoff_sigmas > Config::kTabulatedUpToSigmas) return;
  // u = d^2 / (4 sigma^2) <= cutoff_sigmas^2 / 2; 128 entries per unit of u keep the linear
  // interpolation error below (1/128)^2 / 8 = 7.6e-6 (|exp''| <= 1).
  constexpr double kEntriesPerUnit = 128.0;
  const double u_max = cutoff_m_ * cutoff_m_ * inv_four_sigma2_;
  const auto entries = static_cast<std::size_t>(std::ceil(u_max * kEntriesPerUnit)) + 2;
  table_scale_ = kEntriesPerUnit;
  table_.resize(entries);
  for (std::size_t k = 0; k < entries; ++k) table_[k] = std::exp(-static_cast<double>(k) / kEntriesPerUnit);
}

double BeamCsqmi::kernel(double d_m) const {
  const double u = d_m * d_m * inv_four_sigma2_;
  if (table_.empty()) return std::exp(-u);
  const double x = u * table_scale_;
  const auto k = static_cast<std::size_t>(x);  // d_m <= cutoff_m_: k + 1 < table_.size()
  const double f = x - static_cast<double>(k);
  return table_[k] + f * (table_[k + 1] - table_[k]);
}

double BeamCsqmi::evaluate(std::span<const double> ranges_m, std::span<const double> occupancy, double max_range_m) {
  assert(ranges_m.size() == occupancy.size());
  const std::size_t n = ranges_m.size();
  range_.resize(n + 1);
  p_.resize(n + 1);
  w_.resize(n + 1);
  // Events e_l (cells before l free, l occupied) and e_none (all free). With
  // P_l = prod_{i<=l} (o_i^2 + (1 - o_i)^2), the weights w_l = p(e_l)^2 / P_l are the paper
  // weights p(e_l)^2 prod_{i>l}(...) divided by the common factor prod_i(...), which cancels
  // out of I_CS and keeps every weight in [0, 1] (no underflow on long beams).
  double reach = 1.0;  // prod_{i<l} (1 - o_i)
  double quad = 1.0;   // P_l
  for (std::size_t l = 0; l < n; ++l) {
    const double o = occupancy[l];
    assert(l == 0 || ranges_m[l] >= ranges_m[l - 1]);
    const double pe = o * reach;
    quad *= o * o + (1.0 - o) * (1.0 - o);
    range_[l] = ranges_m[l];
    p_[l] = pe;
    w_[l] = pe * pe / quad;
    reach *= 1.0 - o;
  }
  assert(n == 0 || max_range_m >= ranges_m[n - 1]);
  range_[n] = max_range_m;
  p_[n] = reach;
  w_[n] = reach * reach / quad;

  // Double sums over pairs within the kernel cutoff; ranges are sorted, so a forward window.
  double s1 = 0.0, s2 = 0.0, s3 = 0.0;
  const std::size_t m = n + 1;
  const double* const table = table_.empty() ? nullptr : table_.data();
  const double scale = inv_four_sigma2_ * table_scale_;
  const double cutoff = cutoff_m_;
  for (std::size_t l = 0; l < m; ++l) {
    const double pl = p_[l], wl = w_[l], rl = range_[l];
    s1 += wl;
    s2 += pl * pl;
    s3 += pl * wl;
    if (pl == 0.0) continue;  // w_l = 0 too: no pair through l contributes
    double s2_pairs = 0.0, s3_pairs = 0.0;
    for (std::size_t j = l + 1; j < m; ++j) {
      const double dr = range_[j] - rl;
      if (dr > cutoff) break;
      double g;
      if (table) {  // kernel(), inlined by hand: a call would spill the accumulators
        const double x = dr * dr * scale;
        const auto k = static_cast<std::size_t>(x);
        g = table[k] + (x - static_cast<double>(k)) * (table[k + 1] - table[k]);
      } else {
        g = kernel(dr);
      }
      s2_pairs += p_[j] * g;
      s3_pairs += (pl * w_[j] + p_[j] * wl) * g;
    }
    s2 += 2.0 * pl * s2_pairs;
    s3 += s3_pairs;
  }
  // I_CS = log(g0 S1) + log(P_n g0 S2) - 2 log(g0 P_n S3') with S1 = P_n S1': g0 and P_n cancel.
  const double info = std::log(s1) + std::log(s2) - 2.0 * std::log(s3);
  return info > 0.0 ? info : 0.0;  // >= 0 by Cauchy-Schwarz; clamp rounding noise
}

}  // namespace murmur::planning

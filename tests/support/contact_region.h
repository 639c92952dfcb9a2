#pragma once
// The oracle for planning::ContactMap: points that could have stopped a body, by brute force.

#include <random>
#include <vector>

#include <Eigen/Core>

namespace murmur::testing {

/// Up to `n` points o (uniform, seeded) with |o - stop| > radius_m (the body stood at `stop`,
/// so nothing was there) and |o - (stop + s way)| <= radius_m for some 0 < s <= reach_m (it
/// would have touched them going on): what stopped it. The obvious slow way: rejection
/// sampling in the bounding cube, s tried at 200 even steps.
inline std::vector<Eigen::Vector3d> contactRegionSamples(const Eigen::Vector3d& stop, const Eigen::Vector3d& way,
                                                         double radius_m, double reach_m, int n, unsigned seed) {
  std::mt19937 rng(seed);
  const double half = radius_m + reach_m;
  std::uniform_real_distribution<double> u(-half, half);
  std::vector<Eigen::Vector3d> out;
  for (int tries = 0; tries < 200 * n && static_cast<int>(out.size()) < n; ++tries) {
    const Eigen::Vector3d o = stop + Eigen::Vector3d(u(rng), u(rng), u(rng));
    if ((o - stop).norm() <= radius_m) continue;
    for (int k = 1; k <= 200; ++k)
      if ((o - (stop + way * (reach_m * k / 200.0))).norm() <= radius_m) {
        out.push_back(o);
        break;
      }
  }
  return out;
}

}  // namespace murmur::testing

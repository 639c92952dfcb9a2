// E-step of GmmFitter: each grid cell's candidate components are gathered once into
// structure-of-arrays form, then the cell's points are evaluated against all of them with SIMD
// (detail::eStepCellBest: AVX2 when the CPU has it) and their responsibility-weighted sums are
// flushed from per-cell float sums into the components' double accumulators. docs/mapping_em.md.

#include <limits>

#include "robot_agent/mapping/em/estep_kernel.h"
#include "robot_agent/mapping/em/gmm_fitter.h"

namespace murmur::mapping {
namespace {

// Columns of soa_ (candidate table) and of cell_acc_ (sums), see detail::CellTable.
enum Field : int { kMx, kMy, kMz, kP00, kP11, kP22, kP01x2, kP02x2, kP12x2, kLogNorm };
enum Sum : int { kR, kSx, kSy, kSz, kSxx, kSxy, kSxz, kSyy, kSyz, kSzz };

}  // namespace

double GmmFitter::expectation(double& evaluated_per_point) {
  const std::size_t count = models_.size();
  all_alive_.clear();
  for (std::size_t j = 0; j < count; ++j) {
    acc_[j] = Accumulator{};
    if (alive_[j]) all_alive_.push_back(static_cast<std::uint32_t>(j));
  }
  const detail::EStepCellFn kernel = detail::eStepCellBest();
  double ll = 0.0;
  std::size_t evaluated = 0;
  for (std::size_t c = 0; c < grid_.occupiedCells(); ++c) {
    std::span<const std::uint32_t> list = grid_.candidatesOf(c);
    if (list.empty()) list = all_alive_;  // beyond every k-sigma box: fall back to the whole mixture
    const Eigen::Index kc = static_cast<Eigen::Index>(list.size());
    const Eigen::Index kp = (kc + 7) & ~Eigen::Index{7};  // padded to whole 8-float vectors
    for (Eigen::Index k = 0; k < kp; ++k) {
      if (k < kc) {
        const Model& m = models_[list[static_cast<std::size_t>(k)]];
        soa_.row(k) << m.mean.x(), m.mean.y(), m.mean.z(), m.p00, m.p11, m.p22, 2.0F * m.p01, 2.0F * m.p02,
            2.0F * m.p12, m.log_norm;
      } else {  // padding: log-weight -inf, responsibility exactly 0
        soa_.row(k).setZero();
        soa_(k, kLogNorm) = -std::numeric_limits<float>::infinity();
      }
    }
    cell_acc_.topRows(kp).setZero();
    const auto [first, last] = grid_.positionsOf(c);
    const detail::CellTable table{soa_.data(), soa_.rows(), kc};
    ll += kernel(table, sorted_[first].data(), last - first, lp_.data(), cell_acc_.data());
    evaluated += static_cast<std::size_t>(kc) * (last - first);
    for (Eigen::Index k = 0; k < kc; ++k) {
      Accumulator& a = acc_[list[static_cast<std::size_t>(k)]];
      a.r += cell_acc_(k, kR);
      a.s1 += cell_acc_.row(k).segment<3>(kSx).transpose().cast<double>().matrix();
      for (int s = 0; s < 6; ++s) a.s2[static_cast<std::size_t>(s)] += cell_acc_(k, kSxx + s);
    }
  }
  const double n = static_cast<double>(sorted_.size());
  evaluated_per_point = static_cast<double>(evaluated) / n;
  return ll / n;
}

}  // namespace murmur::mapping

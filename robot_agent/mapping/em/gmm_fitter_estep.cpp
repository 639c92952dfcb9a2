// E-step of GmmFitter: each grid cell's candidate components are gathered once into
// structure-of-arrays form, then every point of the cell is evaluated against them four at a
// time (SSE packets via fixed-size Eigen arrays) and its responsibilities are accumulated into
// per-cell float sums, flushed to the components' double accumulators. docs/mapping_em.md.

#include <algorithm>
#include <cmath>
#include <limits>

#include "robot_agent/mapping/em/gmm_fitter.h"

namespace murmur::mapping {
namespace {

using Packet = Eigen::Array4f;
using PacketMap = Eigen::Map<Packet, Eigen::Aligned16>;
using ConstPacketMap = Eigen::Map<const Packet, Eigen::Aligned16>;

// Fields of the per-cell candidate table (columns of soa_).
enum Field : int { kMx, kMy, kMz, kP00, kP11, kP22, kP01x2, kP02x2, kP12x2, kLogNorm, kFields };
// Fields of the per-cell accumulator table (columns of cell_acc_): r, r d, r d d^T (upper).
enum Sum : int { kR, kSx, kSy, kSz, kSxx, kSxy, kSxz, kSyy, kSyz, kSzz, kSums };

// log of the responsibilities' normalisers, batched: the product of up to 64 sums (each in
// [1, number of candidates]) stays far inside double range, so one log serves 64 points.
class LogSumBatch {
 public:
  void add(float sum) {
    product_ *= static_cast<double>(sum);
    if (++count_ == 64) flush();
  }
  double total() {
    flush();
    return total_;
  }

 private:
  void flush() {
    total_ += std::log(product_);
    product_ = 1.0;
    count_ = 0;
  }
  double product_ = 1.0;
  double total_ = 0.0;
  int count_ = 0;
};

}  // namespace

double GmmFitter::expectation(double& evaluated_per_point) {
  const std::size_t count = models_.size();
  all_alive_.clear();
  for (std::size_t j = 0; j < count; ++j) {
    acc_[j] = Accumulator{};
    if (alive_[j]) all_alive_.push_back(static_cast<std::uint32_t>(j));
  }
  double ll = 0.0;
  LogSumBatch log_sums;
  std::size_t evaluated = 0;
  float* lp = lp_.data();
  for (std::size_t c = 0; c < grid_.occupiedCells(); ++c) {
    std::span<const std::uint32_t> list = grid_.candidatesOf(c);
    if (list.empty()) list = all_alive_;  // beyond every k-sigma box: fall back to the whole mixture
    const Eigen::Index kc = static_cast<Eigen::Index>(list.size());
    const Eigen::Index kp = (kc + 3) & ~Eigen::Index{3};  // padded to whole packets
    // Padding rows have log-weight -inf: responsibility exactly 0.
    for (Eigen::Index k = 0; k < kp; ++k) {
      if (k < kc) {
        const Model& m = models_[list[static_cast<std::size_t>(k)]];
        soa_.row(k) << m.mean.x(), m.mean.y(), m.mean.z(), m.p00, m.p11, m.p22, 2.0F * m.p01, 2.0F * m.p02,
            2.0F * m.p12, m.log_norm;
      } else {
        soa_.row(k).setZero();
        soa_(k, kLogNorm) = -std::numeric_limits<float>::infinity();
      }
    }
    cell_acc_.topRows(kp).setZero();
    const auto col = [&](int field, Eigen::Index k) { return ConstPacketMap(soa_.col(field).data() + k); };
    const auto sum = [&](int s, Eigen::Index k) { return PacketMap(cell_acc_.col(s).data() + k); };
    const auto [first, last] = grid_.positionsOf(c);
    for (std::size_t pos = first; pos < last; ++pos) {
      const Eigen::Vector3f x = sorted_[pos];
      // Pass 1: log-densities and their maximum.
      Packet best4 = Packet::Constant(-std::numeric_limits<float>::infinity());
      for (Eigen::Index k = 0; k < kp; k += 4) {
        const Packet dx = x.x() - col(kMx, k);
        const Packet dy = x.y() - col(kMy, k);
        const Packet dz = x.z() - col(kMz, k);
        const Packet q = col(kP00, k) * dx * dx + col(kP11, k) * dy * dy + col(kP22, k) * dz * dz +
                         col(kP01x2, k) * dx * dy + col(kP02x2, k) * dx * dz + col(kP12x2, k) * dy * dz;
        const Packet l = col(kLogNorm, k) - 0.5F * q;
        PacketMap(lp + k) = l;
        best4 = best4.max(l);
      }
      const float best = best4.maxCoeff();
      if (!std::isfinite(best)) continue;  // only if every q overflowed: the point carries no weight
      // Pass 2: exp relative to the best, clamped at -80 so that far candidates give a tiny
      // normal float, never a (very slow) denormal.
      Packet sum4 = Packet::Zero();
      for (Eigen::Index k = 0; k < kp; k += 4) {
        const Packet e = (PacketMap(lp + k) - best).max(-80.0F).exp();
        PacketMap(lp + k) = e;
        sum4 += e;
      }
      const float total = sum4.sum();
      ll += static_cast<double>(best);
      log_sums.add(total);
      // Pass 3: responsibilities into the cell's sufficient statistics (relative to the means).
      const float inv_total = 1.0F / total;
      for (Eigen::Index k = 0; k < kp; k += 4) {
        const Packet r = PacketMap(lp + k) * inv_total;
        const Packet dx = x.x() - col(kMx, k);
        const Packet dy = x.y() - col(kMy, k);
        const Packet dz = x.z() - col(kMz, k);
        const Packet rx = r * dx;
        const Packet ry = r * dy;
        const Packet rz = r * dz;
        sum(kR, k) += r;
        sum(kSx, k) += rx;
        sum(kSy, k) += ry;
        sum(kSz, k) += rz;
        sum(kSxx, k) += rx * dx;
        sum(kSxy, k) += rx * dy;
        sum(kSxz, k) += rx * dz;
        sum(kSyy, k) += ry * dy;
        sum(kSyz, k) += ry * dz;
        sum(kSzz, k) += rz * dz;
      }
      evaluated += static_cast<std::size_t>(kc);
    }
    for (Eigen::Index k = 0; k < kc; ++k) {
      Accumulator& a = acc_[list[static_cast<std::size_t>(k)]];
      a.r += cell_acc_(k, kR);
      a.s1 += cell_acc_.row(k).segment<3>(kSx).transpose().cast<double>().matrix();
      for (int s = 0; s < 6; ++s) a.s2[static_cast<std::size_t>(s)] += cell_acc_(k, kSxx + s);
    }
  }
  const double n = static_cast<double>(sorted_.size());
  evaluated_per_point = static_cast<double>(evaluated) / n;
  return (ll + log_sums.total()) / n;
}

}  // namespace murmur::mapping

#pragma once

// Brute-force checks of generated worlds: a flood fill of the space a robot sphere may occupy,
// and random directions, both independent of the generators' own geometry.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "world_sim/motion/collision_checker.h"
#include "common/geometry/splitmix64.h"

namespace murmur::scene::testing {

/// Cells of a grid over `box` (edge cell_m) whose centres are free for the checker's sphere
/// (farther than its radius from every triangle), flood-filled through their 6 faces from the
/// cell holding seed_W. Each cell is tested once.
class FreeSpaceFlood {
 public:
  FreeSpaceFlood(const motion::CollisionChecker& checker, const Eigen::AlignedBox3d& box, double cell_m,
                 const Eigen::Vector3d& seed_W)
      : box_(box), cell_m_(cell_m) {
    dims_ = (box.sizes() / cell_m).array().floor().cast<int>().max(1);
    state_.assign(static_cast<std::size_t>(dims_.prod()), kUnknown);
    const Eigen::Vector3i s = cellOf(seed_W);
    if (!inside(s) || !checker.isFree(centre(s))) return;
    std::vector<Eigen::Vector3i> queue{s};
    state_[index(s)] = kReached;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const Eigen::Vector3i c = queue[q];
      reached_.push_back(centre(c));
      for (int axis = 0; axis < 3; ++axis) {
        for (int step : {-1, 1}) {
          Eigen::Vector3i n = c;
          n[axis] += step;
          if (!inside(n) || state_[index(n)] != kUnknown) continue;
          const bool free = checker.isFree(centre(n));
          state_[index(n)] = free ? kReached : kBlocked;
          if (free) queue.push_back(n);
        }
      }
    }
  }

  /// Centres of the reached cells.
  const std::vector<Eigen::Vector3d>& reached() const { return reached_; }
  /// True if the cell holding p_W was reached.
  bool reachedAt(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3i c = cellOf(p_W);
    return inside(c) && state_[index(c)] == kReached;
  }

 private:
  static constexpr std::uint8_t kUnknown = 0, kReached = 1, kBlocked = 2;
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const { return ((p - box_.min()) / cell_m_).array().floor().cast<int>(); }
  Eigen::Vector3d centre(const Eigen::Vector3i& c) const { return box_.min() + cell_m_ * (c.cast<double>().array() + 0.5).matrix(); }
  bool inside(const Eigen::Vector3i& c) const { return (c.array() >= 0).all() && (c.array() < dims_.array()).all(); }
  std::size_t index(const Eigen::Vector3i& c) const {
    return static_cast<std::size_t>(c.x()) +
           static_cast<std::size_t>(dims_.x()) * (static_cast<std::size_t>(c.y()) + static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(c.z()));
  }

  Eigen::AlignedBox3d box_;
  double cell_m_;
  Eigen::Vector3i dims_;
  std::vector<std::uint8_t> state_;
  std::vector<Eigen::Vector3d> reached_;
};

/// A unit vector uniform on the sphere (horizontal only if `horizontal`), from the generators' RNG.
inline Eigen::Vector3d randomDirection(geometry::SplitMix64& rng, bool horizontal) {
  if (horizontal) {
    const double a = rng.uniform(0.0, 2.0 * M_PI);
    return {std::cos(a), std::sin(a), 0.0};
  }
  const double z = rng.uniform(-1.0, 1.0), a = rng.uniform(0.0, 2.0 * M_PI), r = std::sqrt(1.0 - z * z);
  return {r * std::cos(a), r * std::sin(a), z};
}

/// True when the meshes hold the same bytes.
inline bool sameTriangles(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices.size() == b.vertices.size() && a.indices == b.indices &&
         std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(float)) == 0;
}

}  // namespace murmur::scene::testing

#include "world_sim/motion/collision_checker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace murmur::motion {
namespace {

constexpr double kMaxCells = 1 << 24;  // memory bound of the grid offsets (64 MB)

}  // namespace

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, 5.1.5).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return a;  // degenerate triangle
  return a + ab * (vb / denom) + ac * (vc / denom);
}

void CollisionChecker::Config::validate(murmur::config::Issues& issues) const {
  issues.check(radius_m > 0.0, "radius_m", "must be > 0");
  issues.check(cell_size_m > 0.0, "cell_size_m", "must be > 0");
  issues.check(sweep_spacing_fraction > 0.0 && sweep_spacing_fraction <= 0.5, "sweep_spacing_fraction",
               "must be in (0, 0.5]");
}

CollisionChecker::CollisionChecker(scene::TriangleMesh mesh_W, const Config& config)
    : config_(config), mesh_(std::move(mesh_W)) {
  Eigen::AlignedBox3d box = mesh_.bounds();
  if (box.isEmpty()) box = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  origin_W_ = box.min() - Eigen::Vector3d::Constant(config_.cell_size_m);
  const Eigen::Vector3d extent = box.sizes() + Eigen::Vector3d::Constant(2.0 * config_.cell_size_m);
  cell_m_ = config_.cell_size_m;
  while ((extent / cell_m_).array().ceil().prod() > kMaxCells) cell_m_ *= 1.5;
  dims_ = (extent / cell_m_).array().ceil().cast<int>().max(1);
  const auto cell = [&](const Eigen::Vector3d& p) {
    return ((p - origin_W_) / cell_m_).array().floor().cast<int>().max(0).min(dims_.array() - 1).matrix().eval();
  };
  const auto index = [&](int x, int y, int z) {
    return static_cast<std::size_t>((z * dims_.y() + y) * dims_.x() + x);
  };
  // Two passes (count, then fill) build compressed per-cell triangle lists over AABB overlap.
  cell_start_.assign(static_cast<std::size_t>(dims_.prod()) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t i = 1; i < cell_start_.size(); ++i) cell_start_[i] += cell_start_[i - 1];
      cell_tris_.resize(cell_start_.back());
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (std::size_t t = 0; t < mesh_.triangleCount(); ++t) {
      Eigen::AlignedBox3d tb;
      for (int k = 0; k < 3; ++k) tb.extend(mesh_.corner(t, k));
      const Eigen::Vector3i lo = cell(tb.min()), hi = cell(tb.max());
      for (int z = lo.z(); z <= hi.z(); ++z) {
        for (int y = lo.y(); y <= hi.y(); ++y) {
          for (int x = lo.x(); x <= hi.x(); ++x) {
            if (pass == 0) {
              ++cell_start_[index(x, y, z) + 1];
            } else {
              cell_tris_[fill[index(x, y, z)]++] = static_cast<std::uint32_t>(t);
            }
          }
        }
      }
    }
  }
}

double CollisionChecker::clearance(const Eigen::Vector3d& p_W, double search_m) const {
  const auto cell = [&](const Eigen::Vector3d& p) {
    return ((p - origin_W_) / cell_m_).array().floor().cast<int>().max(0).min(dims_.array() - 1).matrix().eval();
  };
  const Eigen::Vector3i lo = cell(p_W - Eigen::Vector3d::Constant(search_m));
  const Eigen::Vector3i hi = cell(p_W + Eigen::Vector3d::Constant(search_m));
  double best2 = std::numeric_limits<double>::infinity();
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const auto c = static_cast<std::size_t>((z * dims_.y() + y) * dims_.x() + x);
        for (std::uint32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
          const std::size_t t = cell_tris_[i];
          const Eigen::Vector3d q = closestPointOnTriangle(p_W, mesh_.corner(t, 0), mesh_.corner(t, 1), mesh_.corner(t, 2));
          best2 = std::min(best2, (q - p_W).squaredNorm());
        }
      }
    }
  }
  return std::sqrt(best2);
}

CollisionChecker::SweepResult CollisionChecker::sweep(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  SweepResult result;
  result.last_free_W = a_W;
  const double length = (b_W - a_W).norm();
  const double spacing = config_.sweep_spacing_fraction * config_.radius_m;
  const int samples = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  for (int i = 1; i <= samples; ++i) {
    const Eigen::Vector3d p = a_W + (b_W - a_W) * (static_cast<double>(i) / samples);
    if (!isFree(p)) {
      // Bisect between the last free sample and this one: the sphere stops against the wall,
      // not up to a sample spacing short of it.
      double free_t = static_cast<double>(i - 1) / samples, blocked_t = static_cast<double>(i) / samples;
      while ((blocked_t - free_t) * length > kStopResolutionM) {
        const double mid_t = 0.5 * (free_t + blocked_t);
        if (isFree(a_W + (b_W - a_W) * mid_t)) {
          free_t = mid_t;
        } else {
          blocked_t = mid_t;
        }
      }
      result.collided = true;
      result.free_fraction = free_t;
      result.last_free_W = a_W + (b_W - a_W) * free_t;
      return result;
    }
    result.last_free_W = p;
  }
  return result;
}

}  // namespace murmur::motion

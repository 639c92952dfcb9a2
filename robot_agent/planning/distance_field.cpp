#include "robot_agent/planning/distance_field.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace murmur::planning {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Closed form of the l1 upwind equation sum_k max(d - a_k, 0) = h: with a sorted ascending,
// d = (h + a_1 + ... + a_m) / m for the largest m with a_m < d.
double l1Update(double a0, double a1, double a2, double h) {
  if (a0 > a1) std::swap(a0, a1);
  if (a1 > a2) std::swap(a1, a2);
  if (a0 > a1) std::swap(a0, a1);
  double d = a0 + h;
  if (a1 < d) {
    d = 0.5 * (h + a0 + a1);
    if (a2 < d) d = (h + a0 + a1 + a2) / 3.0;
  }
  return d;
}

}  // namespace

void DistanceField::Config::validate(config::Issues& issues) const {
  issues.check(boundary_distance_scale >= 0.0, "boundary_distance_scale", "must be >= 0");
}

std::int64_t DistanceField::solve(const GridSnapshot& geometry, const std::vector<std::uint8_t>& traversable,
                                  std::span<const Seed> seeds) {
  assert(static_cast<std::int64_t>(traversable.size()) == geometry.size());
  geometry_.origin_W = geometry.origin_W;
  geometry_.resolution_m = geometry.resolution_m;
  geometry_.dims = geometry.dims;
  const std::size_t n = traversable.size();
  values_.assign(n, kInf);
  accepted_.assign(n, 0);
  using Entry = std::pair<float, std::int32_t>;
  assert(n < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()));
  std::vector<Entry> storage;
  storage.reserve(n / 8 + seeds.size());
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap(std::greater<>{}, std::move(storage));
  for (const Seed& s : seeds) {
    const auto i = static_cast<std::size_t>(s.index);
    if (!traversable[i]) continue;
    const auto v = static_cast<float>(s.distance_m);
    if (v < values_[i]) {
      values_[i] = v;
      heap.emplace(v, static_cast<std::int32_t>(i));
    }
  }
  const int nx = geometry.dims.x(), ny = geometry.dims.y(), nz = geometry.dims.z();
  const std::int64_t sx = 1, sy = nx, sz = std::int64_t{nx} * ny;
  const double h = geometry.resolution_m;
  // Smaller accepted neighbour value along an axis (+inf if none).
  auto axisMin = [&](std::int64_t idx, int coord, int dim, std::int64_t stride) {
    float a = kInf;
    if (coord > 0 && accepted_[static_cast<std::size_t>(idx - stride)]) a = values_[static_cast<std::size_t>(idx - stride)];
    if (coord + 1 < dim && accepted_[static_cast<std::size_t>(idx + stride)])
      a = std::min(a, values_[static_cast<std::size_t>(idx + stride)]);
    return static_cast<double>(a);
  };
  std::int64_t accepted = 0;
  while (!heap.empty()) {
    const auto [value, cell] = heap.top();
    heap.pop();
    const auto ci = static_cast<std::size_t>(cell);
    if (accepted_[ci] || value > values_[ci]) continue;  // stale entry
    accepted_[ci] = 1;
    ++accepted;
    const int i = static_cast<int>(cell % nx);
    const int j = static_cast<int>((cell / nx) % ny);
    const int k = static_cast<int>(cell / sz);
    const std::int64_t nbr[6] = {cell - sx, cell + sx, cell - sy, cell + sy, cell - sz, cell + sz};
    const bool inside[6] = {i > 0, i + 1 < nx, j > 0, j + 1 < ny, k > 0, k + 1 < nz};
    for (int q = 0; q < 6; ++q) {
      if (!inside[q]) continue;
      const std::int64_t nb = nbr[q];
      const auto nbi = static_cast<std::size_t>(nb);
      if (accepted_[nbi] || !traversable[nbi]) continue;
      const int ni = static_cast<int>(nb % nx), nj = static_cast<int>((nb / nx) % ny), nk = static_cast<int>(nb / sz);
      const double d = l1Update(axisMin(nb, ni, nx, sx), axisMin(nb, nj, ny, sy), axisMin(nb, nk, nz, sz), h);
      const auto df = static_cast<float>(d);
      if (df < values_[nbi]) {
        values_[nbi] = df;
        heap.emplace(df, static_cast<std::int32_t>(nb));
      }
    }
  }
  return accepted;
}

DistanceField::Stats DistanceField::compute(const GridSnapshot& geometry, const std::vector<std::uint8_t>& traversable,
                                            std::span<const Eigen::Vector3d> views_W) {
  Stats stats;
  std::vector<Seed> seeds;
  std::vector<Eigen::Vector3d> outside;
  for (const Eigen::Vector3d& v : views_W) {
    const std::optional<std::int64_t> idx = geometry.indexOf(v);
    if (!idx) {
      outside.push_back(v);
    } else if (traversable[static_cast<std::size_t>(*idx)]) {
      seeds.push_back({*idx, 0.0});
      ++stats.interior_sources;
    }
  }
  stats.outside_views = static_cast<int>(outside.size());
  if (!outside.empty()) {
    const int nx = geometry.dims.x(), ny = geometry.dims.y(), nz = geometry.dims.z();
    for (int k = 0; k < nz; ++k) {
      for (int j = 0; j < ny; ++j) {
        const bool face_jk = k == 0 || k == nz - 1 || j == 0 || j == ny - 1;
        const int i_step = face_jk ? 1 : std::max(1, nx - 1);
        for (int i = 0; i < nx; i += i_step) {
          const Eigen::Vector3i ijk(i, j, k);
          const std::int64_t idx = geometry.linear(ijk);
          if (!traversable[static_cast<std::size_t>(idx)]) continue;
          const Eigen::Vector3d c = geometry.cellCenter_W(ijk);
          double best2 = std::numeric_limits<double>::infinity();
          for (const Eigen::Vector3d& v : outside) best2 = std::min(best2, (v - c).squaredNorm());
          seeds.push_back({idx, config_.boundary_distance_scale * std::sqrt(best2)});
          ++stats.boundary_seeds;
        }
      }
    }
  }
  stats.accepted_cells = solve(geometry, traversable, seeds);
  return stats;
}

double DistanceField::distance_m(const Eigen::Vector3d& p_W) const {
  const std::optional<std::int64_t> idx = geometry_.indexOf(p_W);
  if (!idx || values_.empty()) return std::numeric_limits<double>::infinity();
  return distanceAt(*idx);
}

double DistanceField::reward(const Eigen::Vector3d& start_W, const Eigen::Vector3d& end_W) const {
  const double d0 = distance_m(start_W), d1 = distance_m(end_W);
  if (!std::isfinite(d0) || !std::isfinite(d1)) return 0.0;
  return std::max(d0 - d1, 0.0);
}

std::vector<std::int64_t> frontierCells(const GridSnapshot& grid, const std::vector<std::uint8_t>& free_mask,
                                        double unknown_band) {
  std::vector<std::int64_t> out;
  const Eigen::Vector3i offsets[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (std::int64_t idx = 0; idx < grid.size(); ++idx) {
    if (!free_mask[static_cast<std::size_t>(idx)]) continue;
    const Eigen::Vector3i ijk = grid.unlinear(idx);
    for (const Eigen::Vector3i& o : offsets) {
      const Eigen::Vector3i nb = ijk + o;
      if (!grid.contains(nb)) continue;
      if (std::abs(grid.occupancy[static_cast<std::size_t>(grid.linear(nb))] - 0.5) <= unknown_band) {
        out.push_back(idx);
        break;
      }
    }
  }
  return out;
}

}  // namespace murmur::planning

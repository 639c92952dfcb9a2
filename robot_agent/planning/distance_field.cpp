#include "robot_agent/planning/distance_field.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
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

// Monotone priority queue (radix heap) on the bit patterns of non-negative floats, which order
// like the floats. Fast marching only pushes values above the last one popped (an update is at
// least h / 3 above its smallest accepted neighbour), so this is exact; it avoids the cache
// misses of a binary heap with stale entries.
class RadixHeap {
 public:
  bool empty() const { return size_ == 0; }
  void push(float value, std::uint32_t cell) {
    const std::uint32_t key = std::max(std::bit_cast<std::uint32_t>(value), last_);
    buckets_[bucketOf(key)].push_back({key, cell});
    ++size_;
  }
  /// Removes an entry of smallest key; returns its cell.
  std::uint32_t pop() {
    if (buckets_[0].empty()) {
      std::size_t b = 1;
      while (buckets_[b].empty()) ++b;
      std::uint32_t lowest = buckets_[b].front().key;
      for (const Item& it : buckets_[b]) lowest = std::min(lowest, it.key);
      last_ = lowest;
      for (const Item& it : buckets_[b]) buckets_[bucketOf(it.key)].push_back(it);
      buckets_[b].clear();
    }
    const Item it = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return it.cell;
  }

 private:
  struct Item {
    std::uint32_t key;
    std::uint32_t cell;
  };
  std::size_t bucketOf(std::uint32_t key) const {
    return key == last_ ? 0 : static_cast<std::size_t>(32 - std::countl_zero(key ^ last_));
  }
  std::array<std::vector<Item>, 33> buckets_;
  std::uint32_t last_ = 0;
  std::size_t size_ = 0;
};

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
  assert(n < (std::size_t{1} << 32));
  RadixHeap heap;
  for (const Seed& s : seeds) {
    const auto i = static_cast<std::size_t>(s.index);
    assert(s.distance_m >= 0.0);
    if (!traversable[i]) continue;
    const auto v = static_cast<float>(s.distance_m);
    if (v < values_[i]) {
      values_[i] = v;
      heap.push(v, static_cast<std::uint32_t>(s.index));
    }
  }
  const Eigen::Vector3i dims = geometry.dims;
  const std::int64_t stride[3] = {1, dims.x(), std::int64_t{dims.x()} * dims.y()};
  const double h = geometry.resolution_m;
  // Smaller accepted neighbour value of cell `idx` (coordinates c) along `axis`, +inf if none.
  auto axisMin = [&](std::int64_t idx, const Eigen::Vector3i& c, int axis) {
    float a = kInf;
    const std::int64_t st = stride[axis];
    if (c[axis] > 0 && accepted_[static_cast<std::size_t>(idx - st)]) a = values_[static_cast<std::size_t>(idx - st)];
    if (c[axis] + 1 < dims[axis] && accepted_[static_cast<std::size_t>(idx + st)])
      a = std::min(a, values_[static_cast<std::size_t>(idx + st)]);
    return static_cast<double>(a);
  };
  std::int64_t accepted = 0;
  while (!heap.empty()) {
    const auto cell = static_cast<std::int64_t>(heap.pop());
    const auto ci = static_cast<std::size_t>(cell);
    if (accepted_[ci]) continue;  // stale entry: the cell was pushed again with a lower value
    accepted_[ci] = 1;
    ++accepted;
    const Eigen::Vector3i c = geometry.unlinear(cell);
    for (int axis = 0; axis < 3; ++axis) {
      for (int dir = -1; dir <= 1; dir += 2) {
        Eigen::Vector3i nc = c;
        nc[axis] += dir;
        if (nc[axis] < 0 || nc[axis] >= dims[axis]) continue;
        const std::int64_t nb = cell + dir * stride[axis];
        const auto nbi = static_cast<std::size_t>(nb);
        if (accepted_[nbi] || !traversable[nbi]) continue;
        const double d = l1Update(axisMin(nb, nc, 0), axisMin(nb, nc, 1), axisMin(nb, nc, 2), h);
        const auto df = static_cast<float>(d);
        if (df < values_[nbi]) {
          values_[nbi] = df;
          heap.push(df, static_cast<std::uint32_t>(nb));
        }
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
  stats.boundary_seeds = appendBoundarySeeds(geometry, traversable, outside, seeds);
  stats.accepted_cells = solve(geometry, traversable, seeds);
  return stats;
}

std::int64_t DistanceField::appendBoundarySeeds(const GridSnapshot& geometry, const std::vector<std::uint8_t>& traversable,
                                               std::span<const Eigen::Vector3d> outside_W, std::vector<Seed>& seeds) const {
  if (outside_W.empty()) return 0;
  std::int64_t appended = 0;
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
        for (const Eigen::Vector3d& v : outside_W) best2 = std::min(best2, (v - c).squaredNorm());
        seeds.push_back({idx, config_.boundary_distance_scale * std::sqrt(best2)});
        ++appended;
      }
    }
  }
  return appended;
}

double DistanceField::distance_m(const Eigen::Vector3d& p_W) const {
  const std::optional<std::int64_t> idx = geometry_.indexOf(p_W);
  if (!idx || values_.empty()) return std::numeric_limits<double>::infinity();
  return distanceAt(*idx);
}

double DistanceField::reward(const Eigen::Vector3d& start_W, const Eigen::Vector3d& end_W) const {
  return progress(distance_m(start_W), end_W);
}

double DistanceField::progress(double d0, const Eigen::Vector3d& p_W) const {
  if (!std::isfinite(d0)) return 0.0;
  const double d1 = distance_m(p_W);
  if (!std::isfinite(d1)) return 0.0;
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

#include "robot_agent/planning/safe_set.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace murmur::planning {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Felzenszwalb & Huttenlocher (2012), 1D lower envelope of parabolas f(q) + (p - q)^2 over a
// strided line. Entries at +inf are not sites and are skipped. With `nearest`, each entry's
// nearest site (a packed offset from the entry, packSiteOffset) follows its parabola, moved
// by the line's offset (`unit` per step along the line). Scratch arrays are reused.
struct Envelope1d {
  std::vector<float> f;
  std::vector<std::int32_t> g;
  std::vector<int> v;
  std::vector<double> z;

  void run(float* data, std::int32_t* nearest, int n, std::int64_t stride, std::int32_t unit) {
    f.resize(static_cast<std::size_t>(n));
    g.resize(static_cast<std::size_t>(n));
    v.resize(static_cast<std::size_t>(n));
    z.resize(static_cast<std::size_t>(n) + 1);
    int count = 0;
    for (int q = 0; q < n; ++q) {
      f[static_cast<std::size_t>(q)] = data[q * stride];
      if (nearest) g[static_cast<std::size_t>(q)] = nearest[q * stride];
      if (f[static_cast<std::size_t>(q)] < kInf) ++count;
    }
    if (count == 0) return;
    int k = -1;
    for (int q = 0; q < n; ++q) {
      const double fq = f[static_cast<std::size_t>(q)];
      if (!(fq < kInf)) continue;
      if (k < 0) {
        k = 0;
        v[0] = q;
        z[0] = -std::numeric_limits<double>::infinity();
        z[1] = std::numeric_limits<double>::infinity();
        continue;
      }
      // z[0] = -inf stops the loop at k = 0.
      double s = 0.0;
      while (true) {
        const int r = v[static_cast<std::size_t>(k)];
        s = ((fq + double(q) * q) - (double(f[static_cast<std::size_t>(r)]) + double(r) * r)) / (2.0 * (q - r));
        if (s > z[static_cast<std::size_t>(k)]) break;
        --k;
      }
      ++k;
      v[static_cast<std::size_t>(k)] = q;
      z[static_cast<std::size_t>(k)] = s;
      z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z[static_cast<std::size_t>(k) + 1] < q) ++k;
      const int r = v[static_cast<std::size_t>(k)];
      const double dq = q - r;
      data[q * stride] = static_cast<float>(dq * dq + f[static_cast<std::size_t>(r)]);
      if (nearest) nearest[q * stride] = g[static_cast<std::size_t>(r)] + (r - q) * unit;
    }
  }
};

// A nearest site's offset from its cell, 10 bits per axis with a bias of 512 (grids up to 512
// cells along an axis); offsets add as packed values while no field overflows.
constexpr std::int32_t kOffsetBias = 512;
constexpr std::int32_t kUnitY = 1 << 10, kUnitZ = 1 << 20;
constexpr std::int32_t kZeroOffset = kOffsetBias | (kOffsetBias << 10) | (kOffsetBias << 20);
Eigen::Vector3i unpackSiteOffset(std::int32_t packed) {
  return {(packed & 1023) - kOffsetBias, ((packed >> 10) & 1023) - kOffsetBias, ((packed >> 20) & 1023) - kOffsetBias};
}

// Half the diagonal of a cell, in cells: how far a point of a cell lies from its centre.
constexpr double kHalfDiagonalCells = 0.8660254037844386;

}  // namespace

void SafeSet::Config::validate(config::Issues& issues) const {
  issues.check(collision_radius_m >= 0.0, "collision_radius_m", "must be >= 0");
  issues.check(truncation_m > collision_radius_m, "truncation_m", "must be > collision_radius_m");
  issues.check(free_max_probability >= 0.0 && free_max_probability < 1.0, "free_max_probability", "must be in [0, 1)");
  issues.check(sample_interval_s > 0.0, "sample_interval_s", "must be > 0");
}

std::vector<float> squaredEdt(const std::vector<std::uint8_t>& sites, const Eigen::Vector3i& dims,
                              std::vector<std::int32_t>* nearest) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::int64_t nxy = std::int64_t{nx} * ny;
  std::vector<float> d2(sites.size(), kInf);
  assert(static_cast<std::int64_t>(sites.size()) == nxy * nz);
  assert(!nearest || (nx < kOffsetBias && ny < kOffsetBias && nz < kOffsetBias));
  std::int32_t* near = nullptr;
  if (nearest) {
    nearest->assign(sites.size(), kZeroOffset);
    near = nearest->data();
  }
  // Pass 1 (x): distance to the nearest site on the row, two sweeps.
  for (std::int64_t row = 0; row < std::int64_t{ny} * nz; ++row) {
    const std::int64_t base = row * nx;
    int last = -1;
    for (int i = 0; i < nx; ++i) {
      if (sites[static_cast<std::size_t>(base + i)]) last = i;
      if (last >= 0) {
        d2[static_cast<std::size_t>(base + i)] = static_cast<float>(i - last);
        if (near) near[base + i] = kZeroOffset + (last - i);
      }
    }
    last = -1;
    for (int i = nx - 1; i >= 0; --i) {
      if (sites[static_cast<std::size_t>(base + i)]) last = i;
      float& cell = d2[static_cast<std::size_t>(base + i)];
      if (last >= 0 && static_cast<float>(last - i) < cell) {
        cell = static_cast<float>(last - i);
        if (near) near[base + i] = kZeroOffset + (last - i);
      }
      if (cell < kInf) cell *= cell;
    }
  }
  // Passes 2 (y) and 3 (z): parabola envelopes on the squared distances.
  Envelope1d env;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) env.run(d2.data() + k * nxy + i, near ? near + k * nxy + i : nullptr, ny, nx, kUnitY);
  for (std::int64_t ij = 0; ij < nxy; ++ij) env.run(d2.data() + ij, near ? near + ij : nullptr, nz, nxy, kUnitZ);
  return d2;
}

void SafeSet::update(const GridSnapshot& grid) {
  assert(static_cast<std::int64_t>(grid.occupancy.size()) == grid.size());
  geometry_.origin_W = grid.origin_W;
  geometry_.resolution_m = grid.resolution_m;
  geometry_.dims = grid.dims;
  std::vector<std::uint8_t> sites(grid.occupancy.size());
  const auto p_free = static_cast<float>(config_.free_max_probability);
  for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = grid.occupancy[i] > p_free ? 1 : 0;
  std::vector<std::int32_t> nearest;
  std::vector<float> d2 = squaredEdt(sites, grid.dims, &nearest);
  const auto h = static_cast<float>(grid.resolution_m);
  const auto trunc = static_cast<float>(config_.truncation_m);
  // Sites farther than the truncation (plus the neighbourhood clearance_m() looks at) never
  // decide a clearance: they are stored as "none".
  const int reach = static_cast<int>(std::ceil(config_.truncation_m / grid.resolution_m)) + 2;
  const int limit = std::min(reach, 127);
  distance_m_.resize(d2.size());
  site_offset_.assign(d2.size(), SiteOffset{});
  const int nx = grid.dims.x(), ny = grid.dims.y(), nz = grid.dims.z();
  std::size_t idx = 0;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i, ++idx) {
        float sq = d2[idx];
        if (config_.boundary_is_obstacle) {
          // The nearest outside cell centre lies straight across the nearest face.
          const int face = std::min({i + 1, nx - i, j + 1, ny - j, k + 1, nz - k});
          sq = std::min(sq, static_cast<float>(face) * static_cast<float>(face));
        }
        distance_m_[idx] = std::min(trunc, std::sqrt(sq) * h);
        if (d2[idx] < kInf) {
          const Eigen::Vector3i off = unpackSiteOffset(nearest[idx]);
          if (off.cwiseAbs().maxCoeff() <= limit)
            site_offset_[idx] = {static_cast<std::int8_t>(off.x()), static_cast<std::int8_t>(off.y()),
                                 static_cast<std::int8_t>(off.z()), 1};
        }
      }
    }
  }
}

std::vector<std::uint8_t> SafeSet::safeMask() const {
  std::vector<std::uint8_t> mask(distance_m_.size());
  const auto r = static_cast<float>(config_.collision_radius_m);
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = distance_m_[i] >= r ? 1 : 0;
  return mask;
}

double SafeSet::pointClearance(const Eigen::Vector3i& c, const Eigen::Vector3d& p_W) const {
  // The nearest obstacle centre of p is, but for rounding, the nearest site of p's cell or of
  // one of its 26 neighbours (the sites' Voronoi cells around p contain one of those centres
  // unless p lies near a bisector, where the candidates are as near). Tested against brute
  // force in SafeSet.PointClearanceMatchesTheNearestObstacleCentre.
  const double h = geometry_.resolution_m;
  const Eigen::Vector3d q = (p_W - geometry_.origin_W) / h - Eigen::Vector3d::Constant(0.5);  // cell-centre units
  double best2 = std::numeric_limits<double>::infinity();
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
        if (!geometry_.contains(n)) continue;
        const SiteOffset& o = site_offset_[static_cast<std::size_t>(geometry_.linear(n))];
        if (!o.valid) continue;
        const Eigen::Vector3d s(n.x() + o.dx, n.y() + o.dy, n.z() + o.dz);
        best2 = std::min(best2, (q - s).squaredNorm());
      }
  double best = std::sqrt(best2) * h;
  if (config_.boundary_is_obstacle) {
    // The nearest outside cell centre straight across each face.
    for (int a = 0; a < 3; ++a) best = std::min({best, (q[a] + 1.0) * h, (geometry_.dims[a] - q[a]) * h});
  }
  return std::min(best, config_.truncation_m);
}

std::optional<double> SafeSet::clearance_m(const Eigen::Vector3d& p_W) const {
  const std::optional<std::int64_t> idx = geometry_.indexOf(p_W);
  if (!idx || distance_m_.empty()) return std::nullopt;
  const double centre_m = distance_m(*idx);
  // Far from everything (beyond the truncation less the cell's half diagonal): the truncated value.
  if (centre_m >= config_.truncation_m) return centre_m;
  return pointClearance(geometry_.unlinear(*idx), p_W);
}

bool SafeSet::keeps(const Eigen::Vector3d& p_W, double clearance) const {
  const std::optional<std::int64_t> idx = geometry_.indexOf(p_W);
  if (!idx || distance_m_.empty()) return false;
  // |p - site| differs from the cell centre's distance by at most the cell's half diagonal:
  // only points in that band need the exact look-up.
  const double centre_m = distance_m(*idx);
  const double band_m = kHalfDiagonalCells * geometry_.resolution_m;
  if (centre_m - band_m >= clearance) return true;
  if (centre_m + band_m < clearance) return false;
  return pointClearance(geometry_.unlinear(*idx), p_W) >= clearance;
}

bool SafeSet::keeps(const motion::PolySegment& segment, double clearance) const {
  const int n = std::max(1, static_cast<int>(std::ceil(segment.duration_s / config_.sample_interval_s)));
  for (int i = 0; i <= n; ++i) {
    if (!keeps(segment.evaluate(segment.duration_s * i / n).position_m, clearance)) return false;
  }
  return true;
}

bool SafeSet::isSafe(const motion::PolyTrajectory& trajectory) const {
  if (trajectory.empty()) return false;
  for (const motion::PolySegment& seg : trajectory.segments())
    if (!isSafe(seg)) return false;
  return true;
}

}  // namespace murmur::planning

#include "deploy/map_safety/mesh_solids.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <utility>

namespace murmur::map_safety {
namespace {

// Rows run this far off the cell centres (m, along the two other axes): grids and meshes both
// use round coordinates, and a row through a shared edge or vertex would count it twice or not
// at all. Any offset below a cell's size works; these are not multiples of common spacings.
constexpr double kRowOffsetU = 3.71e-6;
constexpr double kRowOffsetV = 5.29e-6;

// Vertices this close are one when matching edges (openEdges): generators that close
// a surface by trigonometry (a sphere's seam and poles) place its copies a few ulps apart.
constexpr double kSamePositionM = 1e-6;

// A surface whose area vectors nearly cancel encloses a volume despite small defects (the
// tunnels' skin has unmatched edges where its pieces meet, yet cancels to within 0.3 %); a
// ground quad or a one-sided wall does not.
constexpr double kWatertightAreaFraction = 0.01;

using PositionKey = std::array<std::int64_t, 3>;

struct PositionHash {
  std::size_t operator()(const PositionKey& p) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (const std::int64_t c : p) h = (h ^ static_cast<std::uint64_t>(c)) * 0x100000001b3ULL;
    return static_cast<std::size_t>(h);
  }
};

// 2D cross product of (p - o) and (q - o) in the (u, v) plane.
double cross2(double ou, double ov, double pu, double pv, double qu, double qv) {
  return (pu - ou) * (qv - ov) - (pv - ov) * (qu - ou);
}

}  // namespace

MeshSolids::MeshSolids(const scene::TriangleMesh& mesh_W) {
  // Vertices by position, so that faces meeting at duplicated vertices still share an edge.
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> ids;
  std::vector<std::uint32_t> id_of(mesh_W.vertexCount());
  for (std::size_t v = 0; v < mesh_W.vertexCount(); ++v) {
    const Eigen::Vector3d p = mesh_W.vertex(v) / kSamePositionM;
    const PositionKey key{std::llround(p.x()), std::llround(p.y()), std::llround(p.z())};
    id_of[v] = ids.try_emplace(key, static_cast<std::uint32_t>(ids.size())).first->second;
  }
  // Per undirected edge, directed uses one way minus the other: 0 everywhere when closed.
  std::unordered_map<std::uint64_t, int> balance;
  const Eigen::Vector3d ref = mesh_W.bounds().center();  // volume about a nearby point: less cancellation
  Eigen::Vector3d area_sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  triangles_.reserve(mesh_W.triangleCount());
  for (std::size_t t = 0; t < mesh_W.triangleCount(); ++t) {
    Triangle tri{mesh_W.corner(t, 0), mesh_W.corner(t, 1), mesh_W.corner(t, 2), {}, {}};
    tri.normal = (tri.b - tri.a).cross(tri.c - tri.a);
    if (tri.normal.squaredNorm() == 0.0) continue;
    tri.box.extend(tri.a);
    tri.box.extend(tri.b);
    tri.box.extend(tri.c);
    signed_volume_m3_ += (tri.a - ref).dot((tri.b - ref).cross(tri.c - ref)) / 6.0;
    area_sum += 0.5 * tri.normal;
    area += 0.5 * tri.normal.norm();
    triangles_.push_back(tri);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t from = id_of[mesh_W.indices[3 * t + static_cast<std::size_t>(k)]];
      const std::uint32_t to = id_of[mesh_W.indices[3 * t + static_cast<std::size_t>((k + 1) % 3)]];
      if (from == to) continue;  // an edge shorter than kSamePositionM
      const auto [lo, hi] = std::minmax(from, to);
      balance[(std::uint64_t{lo} << 32) | hi] += from < to ? 1 : -1;
    }
  }
  for (const auto& [edge, uses] : balance) open_edges_ += uses != 0 ? 1 : 0;
  net_area_fraction_ = area > 0.0 ? area_sum.norm() / area : 1.0;
  outside_winding_ = net_area_fraction_ < kWatertightAreaFraction && signed_volume_m3_ < 0.0 ? 1 : 0;
}

std::vector<std::uint8_t> MeshSolids::cellMask(const Eigen::Vector3d& origin_W, double resolution_m,
                                               const Eigen::Vector3i& dims) const {
  const std::size_t cells = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  std::vector<std::uint8_t> votes(cells, 0);
  const auto cellIndex = [&dims](int x, int y, int z) {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(dims.x()) * (y + static_cast<std::size_t>(dims.y()) * z);
  };
  std::vector<std::vector<std::pair<double, int>>> rows;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double u0 = origin_W[u] + 0.5 * resolution_m + kRowOffsetU;  // row (0, 0)'s position
    const double v0 = origin_W[v] + 0.5 * resolution_m + kRowOffsetV;
    const double far = origin_W[axis] + dims[axis] * resolution_m;  // crossings beyond do not count
    rows.assign(static_cast<std::size_t>(dims[u]) * dims[v], {});
    for (const Triangle& tri : triangles_) {
      if (tri.normal[axis] == 0.0 || tri.box.min()[axis] >= far) continue;  // parallel to the rows, or past them
      const int iu0 = std::max(0, static_cast<int>(std::ceil((tri.box.min()[u] - u0) / resolution_m)));
      const int iu1 = std::min(dims[u] - 1, static_cast<int>(std::floor((tri.box.max()[u] - u0) / resolution_m)));
      const int iv0 = std::max(0, static_cast<int>(std::ceil((tri.box.min()[v] - v0) / resolution_m)));
      const int iv1 = std::min(dims[v] - 1, static_cast<int>(std::floor((tri.box.max()[v] - v0) / resolution_m)));
      const int sign = tri.normal[axis] < 0.0 ? 1 : -1;  // a ray along +axis enters against the normal
      for (int iv = iv0; iv <= iv1; ++iv)
        for (int iu = iu0; iu <= iu1; ++iu) {
          const double pu = u0 + iu * resolution_m, pv = v0 + iv * resolution_m;
          const double e0 = cross2(tri.a[u], tri.a[v], tri.b[u], tri.b[v], pu, pv);
          const double e1 = cross2(tri.b[u], tri.b[v], tri.c[u], tri.c[v], pu, pv);
          const double e2 = cross2(tri.c[u], tri.c[v], tri.a[u], tri.a[v], pu, pv);
          if (!((e0 > 0.0 && e1 > 0.0 && e2 > 0.0) || (e0 < 0.0 && e1 < 0.0 && e2 < 0.0))) continue;
          // Where the row meets the triangle's plane: normal . (p - a) = 0.
          const double t = tri.a[axis] - (tri.normal[u] * (pu - tri.a[u]) + tri.normal[v] * (pv - tri.a[v])) / tri.normal[axis];
          rows[static_cast<std::size_t>(iu) + static_cast<std::size_t>(dims[u]) * iv].emplace_back(t, sign);
        }
    }
    for (int iv = 0; iv < dims[v]; ++iv)
      for (int iu = 0; iu < dims[u]; ++iu) {
        std::vector<std::pair<double, int>>& row = rows[static_cast<std::size_t>(iu) + static_cast<std::size_t>(dims[u]) * iv];
        std::sort(row.begin(), row.end());
        int winding = outside_winding_;
        std::size_t next = 0;
        for (int i = 0; i < dims[axis]; ++i) {
          const double s = origin_W[axis] + (i + 0.5) * resolution_m;
          for (; next < row.size() && row[next].first < s; ++next) winding += row[next].second;
          if (winding <= 0) continue;
          Eigen::Vector3i ijk;
          ijk[axis] = i;
          ijk[u] = iu;
          ijk[v] = iv;
          ++votes[cellIndex(ijk.x(), ijk.y(), ijk.z())];
        }
      }
  }
  for (std::uint8_t& c : votes) c = c >= 2 ? 1 : 0;
  return votes;
}

bool MeshSolids::contains(const Eigen::Vector3d& p_W) const {
  constexpr double kCellM = 1.0;  // one cell centred on p_W
  return cellMask(p_W.array() - 0.5 * kCellM, kCellM, Eigen::Vector3i::Ones())[0] != 0;
}

}  // namespace murmur::map_safety

#include "world_sim/scene/tunnel_field.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/geometry/splitmix64.h"
#include "world_sim/scene/surface_nets.h"

namespace murmur::scene {
namespace {

constexpr double kTunnelCornerM = 0.6;   // rounding of a tunnel's cross-section
constexpr double kChamberCornerM = 1.0;  // rounding of a chamber's edges
constexpr float kRock = 1.0F;            // field value where no primitive reaches
constexpr std::uint16_t kNoOwner = 0xFFFF;

/// Smooth value noise in [-1, 1]: seeded lattice values, smoothstep-weighted trilinear blend.
class ValueNoise {
 public:
  ValueNoise(std::uint64_t seed, double wavelength_m) : seed_(seed), inv_wavelength_(1.0 / wavelength_m) {}

  /// Noise at p_W on an independent field per channel.
  double operator()(const Eigen::Vector3d& p_W, std::uint64_t channel) const {
    const Eigen::Vector3d g = p_W * inv_wavelength_;
    const Eigen::Vector3d f = g.array().floor();
    const Eigen::Vector3d t = g - f;
    const Eigen::Vector3d s = t.array() * t.array() * (3.0 - 2.0 * t.array());
    const auto ix = static_cast<std::int64_t>(f.x()), iy = static_cast<std::int64_t>(f.y()), iz = static_cast<std::int64_t>(f.z());
    double sum = 0.0;
    for (int c = 0; c < 8; ++c) {
      const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
      const double w = (dx ? s.x() : 1.0 - s.x()) * (dy ? s.y() : 1.0 - s.y()) * (dz ? s.z() : 1.0 - s.z());
      sum += w * lattice(ix + dx, iy + dy, iz + dz, channel);
    }
    return sum;
  }

 private:
  double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t channel) const {
    geometry::SplitMix64 rng(seed_ ^ (static_cast<std::uint64_t>(x) * geometry::kGoldenGamma) ^ (static_cast<std::uint64_t>(y) * 0xc2b2ae3d27d4eb4fULL) ^
            (static_cast<std::uint64_t>(z) * 0x165667b19e3779f9ULL) ^ (channel * 0x27d4eb2f165667c5ULL));
    return rng.uniform(-1.0, 1.0);
  }

  std::uint64_t seed_;
  double inv_wavelength_;
};

/// Signed distance to a rectangle of half extents (hu, hv) centred at the origin, corners rounded by r.
double roundedRect(double u, double v, double hu, double hv, double r) {
  r = std::clamp(r, 0.0, std::min(hu, hv));
  const double qu = std::abs(u) - (hu - r), qv = std::abs(v) - (hv - r);
  return std::hypot(std::max(qu, 0.0), std::max(qv, 0.0)) + std::min(std::max(qu, qv), 0.0) - r;
}

struct Primitive {
  enum class Kind { kSegment, kNode, kChamber, kStope } kind;
  int index;
  Eigen::AlignedBox3d bounds_W;  // every sample within two cells of its surface
};

/// The network's air as a signed distance field (negative inside).
class AirField {
 public:
  AirField(const TunnelNetwork& net, const TunnelCarving& c) : net_(net), c_(c), noise_(c.seed ^ 0x6a09e667f3bcc909ULL, c.roughness_wavelength_m) {}

  double operator()(const Primitive& p, const Eigen::Vector3d& x) const {
    switch (p.kind) {
      case Primitive::Kind::kSegment: return segment(net_.segments[static_cast<std::size_t>(p.index)], x);
      case Primitive::Kind::kNode: return node(net_.nodes[static_cast<std::size_t>(p.index)], x);
      case Primitive::Kind::kChamber: return chamber(net_.chambers[static_cast<std::size_t>(p.index)], x);
      case Primitive::Kind::kStope: return stope(net_.stopes[static_cast<std::size_t>(p.index)], x);
    }
    return kRock;
  }

 private:
  double wall(const Eigen::Vector3d& x) const { return c_.roughness_m * noise_(x, 0); }
  double roof(const Eigen::Vector3d& x) const { return c_.roughness_m * noise_(x, 1); }

  /// Cross-section in (lateral u, height v above the floor at the foot point), ends cut square.
  double segment(const TunnelSegment& s, const Eigen::Vector3d& x) const {
    const Eigen::Vector2d a = s.start_W.head<2>(), d = s.end_W.head<2>() - a;
    const double length = d.norm();
    const Eigen::Vector2d dir = d / length, side(-dir.y(), dir.x());
    const double along = (x.head<2>() - a).dot(dir), u = (x.head<2>() - a).dot(side);
    const double v = x.z() - s.floorZ(std::clamp(along, 0.0, length));
    const double half_width = 0.5 * s.width_m + wall(x), top = s.height_m + roof(x);
    const double section = roundedRect(u, v - 0.5 * top, half_width, 0.5 * top, kTunnelCornerM);
    const double beyond = std::max(-along, along - length);
    return beyond > 0.0 ? std::hypot(std::max(section, 0.0), beyond) : section;
  }

  /// A round shaft: the same cross-section turned about the node's vertical axis.
  double node(const TunnelNode& n, const Eigen::Vector3d& x) const {
    const double r = (x.head<2>() - n.floor_W.head<2>()).norm(), v = x.z() - n.floor_W.z();
    const double top = n.height_m + roof(x);
    return roundedRect(r, v - 0.5 * top, n.radius_m + wall(x), 0.5 * top, kTunnelCornerM);
  }

  double chamber(const TunnelChamber& ch, const Eigen::Vector3d& x) const {
    const double top = ch.size_m.z() + roof(x);
    const Eigen::Vector3d half(0.5 * ch.size_m.x() + wall(x), 0.5 * ch.size_m.y() + c_.roughness_m * noise_(x, 2), 0.5 * top);
    const Eigen::Vector3d centre = ch.floor_centre_W + Eigen::Vector3d(0.0, 0.0, 0.5 * top);
    const Eigen::Vector3d q = (x - centre).cwiseAbs() - (half.array() - kChamberCornerM).matrix();
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - kChamberCornerM;
  }

  /// A box over the opening in (along, lateral u, z): ends square across the tunnel, sides the
  /// tunnel's own walls (same half width, same noise), from half the tunnel's height above its
  /// floor (inside its air, so the two join without a seam) up to the cap; edges rounded.
  double stope(const TunnelStope& st, const Eigen::Vector3d& x) const {
    const TunnelSegment& s = net_.segments[static_cast<std::size_t>(st.segment)];
    const Eigen::Vector2d a = s.start_W.head<2>(), dir = (s.end_W - s.start_W).head<2>().normalized(), side(-dir.y(), dir.x());
    const double along = (x.head<2>() - a).dot(dir), u = (x.head<2>() - a).dot(side);
    const double bottom = s.floorZ(std::clamp(along, st.from_m, st.to_m)) + 0.5 * s.height_m, top = st.cap_z_m + roof(x);
    const Eigen::Vector3d half(0.5 * (st.to_m - st.from_m) + wall(x), 0.5 * s.width_m + wall(x), 0.5 * (top - bottom));
    const Eigen::Vector3d p(along - 0.5 * (st.from_m + st.to_m), u, x.z() - 0.5 * (bottom + top));
    const Eigen::Vector3d q = p.cwiseAbs() - (half.array() - kTunnelCornerM).matrix();
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - kTunnelCornerM;
  }

  const TunnelNetwork& net_;
  const TunnelCarving& c_;
  ValueNoise noise_;
};

std::vector<Primitive> primitives(const TunnelNetwork& net, const TunnelCarving& c) {
  std::vector<Primitive> out;
  const double pad = 2.0 * c.cell_m + c.roughness_m;
  for (std::size_t k = 0; k < net.segments.size(); ++k) {
    const TunnelSegment& s = net.segments[k];
    Eigen::AlignedBox3d b(s.start_W);
    b.extend(s.end_W);
    b.max().z() += s.height_m;
    const double r = 0.5 * s.width_m + pad;
    out.push_back({Primitive::Kind::kSegment, static_cast<int>(k),
                   {b.min() - Eigen::Vector3d(r, r, pad), b.max() + Eigen::Vector3d(r, r, pad)}});
  }
  for (std::size_t k = 0; k < net.nodes.size(); ++k) {
    const TunnelNode& n = net.nodes[k];
    const double r = n.radius_m + pad;
    out.push_back({Primitive::Kind::kNode, static_cast<int>(k),
                   {n.floor_W - Eigen::Vector3d(r, r, pad), n.floor_W + Eigen::Vector3d(r, r, n.height_m + pad)}});
  }
  for (std::size_t k = 0; k < net.chambers.size(); ++k) {
    const Eigen::AlignedBox3d b = net.chambers[k].box();
    out.push_back({Primitive::Kind::kChamber, static_cast<int>(k),
                   {b.min() - Eigen::Vector3d::Constant(pad), b.max() + Eigen::Vector3d::Constant(pad)}});
  }
  for (std::size_t k = 0; k < net.stopes.size(); ++k) {
    const TunnelStope& st = net.stopes[k];
    const TunnelSegment& s = net.segments[static_cast<std::size_t>(st.segment)];
    const Eigen::Vector2d dir = (s.end_W - s.start_W).head<2>().normalized();
    Eigen::AlignedBox3d b;
    for (double along : {st.from_m, st.to_m}) {
      const Eigen::Vector2d xy = s.start_W.head<2>() + along * dir;
      b.extend(Eigen::Vector3d(xy.x(), xy.y(), s.floorZ(along)));
    }
    b.max().z() = st.cap_z_m;
    const double r = 0.5 * s.width_m + pad;
    out.push_back({Primitive::Kind::kStope, static_cast<int>(k), {b.min() - Eigen::Vector3d(r, r, pad), b.max() + Eigen::Vector3d(r, r, pad)}});
  }
  return out;
}

}  // namespace

World carveTunnels(const TunnelNetwork& net, const TunnelCarving& c) {
  const std::vector<Primitive> prims = primitives(net, c);
  World world;
  if (prims.empty()) return world;
  Eigen::AlignedBox3d all;
  for (const Primitive& p : prims) all.extend(p.bounds_W);

  // Samples on a lattice aligned to multiples of cell_m, with rock all around the air.
  ScalarGrid grid;
  grid.cell_m = c.cell_m;
  const Eigen::Vector3d lo = (all.min() / c.cell_m).array().floor() - 1.0, hi = (all.max() / c.cell_m).array().ceil() + 1.0;
  grid.origin_W = lo * c.cell_m;
  grid.dims = (hi - lo).cast<int>().array() + 1;
  grid.values.assign(static_cast<std::size_t>(grid.dims.prod()), kRock);
  std::vector<std::uint16_t> owner(grid.values.size(), kNoOwner);
  const AirField field(net, c);
  for (std::size_t g = 0; g < prims.size(); ++g) {
    const Eigen::Vector3i from = ((prims[g].bounds_W.min() - grid.origin_W) / c.cell_m).array().floor().cast<int>().max(0);
    const Eigen::Vector3i to = ((prims[g].bounds_W.max() - grid.origin_W) / c.cell_m).array().ceil().cast<int>().min(grid.dims.array() - 1);
    for (int k = from.z(); k <= to.z(); ++k) {
      for (int j = from.y(); j <= to.y(); ++j) {
        for (int i = from.x(); i <= to.x(); ++i) {
          const std::size_t s = grid.index(i, j, k);
          const auto d = static_cast<float>(field(prims[g], grid.point(i, j, k)));
          if (d < grid.values[s]) {
            grid.values[s] = d;
            owner[s] = static_cast<std::uint16_t>(g);
          }
        }
      }
    }
  }

  const auto route = [&](const CrossingEdge& e) { return owner[e.inside] == kNoOwner ? -1 : static_cast<int>(owner[e.inside]); };
  const std::vector<TriangleMesh> meshes = extractSurfaceNets(grid, static_cast<int>(prims.size()), route);
  for (std::size_t g = 0; g < prims.size(); ++g) {
    if (meshes[g].triangleCount() == 0) continue;
    const std::string index = std::to_string(prims[g].index);
    switch (prims[g].kind) {
      case Primitive::Kind::kSegment: world.addGenerated("tunnel_" + index, "procedural:tunnel", meshes[g]); break;
      case Primitive::Kind::kNode: world.addGenerated("junction_" + index, "procedural:junction", meshes[g]); break;
      case Primitive::Kind::kChamber: world.addGenerated("chamber_" + index, "procedural:chamber", meshes[g]); break;
      case Primitive::Kind::kStope:
        world.addGenerated("stope_" + std::to_string(net.stopes[static_cast<std::size_t>(prims[g].index)].segment), "procedural:stope",
                           meshes[g]);
        break;
    }
  }
  return world;
}

}  // namespace murmur::scene

#include "world_sim/scene/office_furniture.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "world_sim/scene/primitives.h"

namespace murmur::scene {
namespace {

constexpr double kGridM = 0.1;          // connectivity grid of a room
constexpr double kDoorKeepDepthM = 1.0;  // nothing stands this close in front of a door
constexpr double kDoorKeepSideM = 0.3;   // beyond each jamb
constexpr double kDoorInnerM = 0.5;      // the point inside the room a door must reach
constexpr double kMinReachedShare = 0.6;

/// A box in a wall's frame: u along the wall from its low corner, w away from the wall face, z up.
struct LocalBox {
  double u0, u1, w0, w1, z0, z1;
};

/// One item against a wall: its boxes and the depth of floor it takes (chair included).
struct Piece {
  double length_m = 0.0, depth_m = 0.0;
  std::vector<LocalBox> boxes;
};

/// Maps wall-frame boxes to W for side 0 (-y wall), 1 (+y), 2 (-x), 3 (+x) of `room`.
Eigen::AlignedBox3d toWorld(const Eigen::AlignedBox2d& room, int side, double along, const LocalBox& b) {
  const auto map = [&](double u, double w, double z) -> Eigen::Vector3d {
    switch (side) {
      case 0: return {room.min().x() + along + u, room.min().y() + w, z};
      case 1: return {room.min().x() + along + u, room.max().y() - w, z};
      case 2: return {room.min().x() + w, room.min().y() + along + u, z};
      default: return {room.max().x() - w, room.min().y() + along + u, z};
    }
  };
  Eigen::AlignedBox3d box(map(b.u0, b.w0, b.z0));
  box.extend(map(b.u1, b.w1, b.z1));
  return box;
}

Piece desk(geometry::SplitMix64& rng) {
  const double l = rng.uniform(1.2, 1.6), m = 0.5 * l;
  return {l, 1.05, {{0.0, l, 0.0, 0.7, 0.71, 0.74}, {0.0, 0.03, 0.02, 0.68, 0.0, 0.71}, {l - 0.03, l, 0.02, 0.68, 0.0, 0.71},
                    {0.03, l - 0.03, 0.02, 0.04, 0.3, 0.71},
                    // Chair: seat on a post, backrest.
                    {m - 0.23, m + 0.23, 0.57, 1.03, 0.42, 0.47}, {m - 0.03, m + 0.03, 0.77, 0.83, 0.0, 0.42},
                    {m - 0.23, m + 0.23, 0.99, 1.03, 0.47, 0.9}}};
}

Piece cabinet(geometry::SplitMix64& rng) {
  const double l = rng.uniform(0.8, 1.2);
  return {l, 0.47, {{0.0, l, 0.01, 0.46, 0.0, rng.uniform(0.9, 1.3)}}};
}

Piece shelf(geometry::SplitMix64& rng) {
  const double l = rng.uniform(0.8, 1.0), h = rng.uniform(1.8, 2.0);
  Piece p{l, 0.37, {{0.0, 0.02, 0.01, 0.36, 0.0, h}, {l - 0.02, l, 0.01, 0.36, 0.0, h}, {0.02, l - 0.02, 0.01, 0.03, 0.0, h}}};
  for (int k = 0; k < 5; ++k) {
    const double z = 0.05 + k * (h - 0.1) / 4.0;
    p.boxes.push_back({0.02, l - 0.02, 0.03, 0.36, z, z + 0.02});
  }
  return p;
}

Piece boxStack(geometry::SplitMix64& rng) {
  Piece p;
  double z = 0.0;
  const int n = 1 + static_cast<int>(rng.below(3));
  for (int k = 0; k < n; ++k) {
    const double a = rng.uniform(0.4, 0.6) - 0.05 * k, h = rng.uniform(0.3, 0.5);
    p.boxes.push_back({0.0, a, 0.01, 0.01 + a, z, z + h});
    p.length_m = std::max(p.length_m, a);
    p.depth_m = std::max(p.depth_m, a + 0.01);
    z += h;
  }
  return p;
}

double distanceToBox(const Eigen::Vector2d& q, const Eigen::AlignedBox2d& b) {
  return (b.min() - q).cwiseMax(q - b.max()).cwiseMax(0.0).norm();
}

/// The room's floor grid: which cells a body of radius r can occupy, and whether the doors connect.
class FloorGrid {
 public:
  FloorGrid(const Eigen::AlignedBox2d& room, double radius_m, std::vector<Eigen::Vector2d> targets)
      : room_(room), radius_m_(radius_m), targets_(std::move(targets)) {
    nx_ = std::max(1, static_cast<int>(std::floor(room.sizes().x() / kGridM)));
    ny_ = std::max(1, static_cast<int>(std::floor(room.sizes().y() / kGridM)));
    base_free_ = reached({});
  }

  /// True when, with `footprints` on the floor, the doors connect and enough floor stays reachable.
  bool connected(const std::vector<Eigen::AlignedBox2d>& footprints) const {
    return reached(footprints) >= kMinReachedShare * base_free_;
  }

 private:
  Eigen::Vector2d centre(int i, int j) const { return room_.min() + kGridM * Eigen::Vector2d(i + 0.5, j + 0.5); }
  bool free(int i, int j, const std::vector<Eigen::AlignedBox2d>& footprints) const {
    const Eigen::Vector2d q = centre(i, j);
    const Eigen::Vector2d to_wall = (q - room_.min()).cwiseMin(room_.max() - q);
    if (to_wall.minCoeff() < radius_m_) return false;
    return std::all_of(footprints.begin(), footprints.end(),
                       [&](const Eigen::AlignedBox2d& f) { return distanceToBox(q, f) >= radius_m_; });
  }
  /// Cells reached from the first target, or 0 if some target is not reached.
  int reached(const std::vector<Eigen::AlignedBox2d>& footprints) const {
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(nx_ * ny_), 0);
    const auto cellOf = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d g = (p - room_.min()) / kGridM;
      return std::pair<int, int>{std::clamp(static_cast<int>(g.x()), 0, nx_ - 1), std::clamp(static_cast<int>(g.y()), 0, ny_ - 1)};
    };
    const auto [si, sj] = cellOf(targets_.front());
    if (!free(si, sj, footprints)) return 0;
    std::deque<std::pair<int, int>> queue{{si, sj}};
    seen[static_cast<std::size_t>(sj * nx_ + si)] = 1;
    int count = 0;
    while (!queue.empty()) {
      const auto [i, j] = queue.front();
      queue.pop_front();
      ++count;
      const int next[4][2] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
      for (const auto& [a, b] : next) {
        if (a < 0 || b < 0 || a >= nx_ || b >= ny_ || seen[static_cast<std::size_t>(b * nx_ + a)]) continue;
        if (!free(a, b, footprints)) continue;
        seen[static_cast<std::size_t>(b * nx_ + a)] = 1;
        queue.emplace_back(a, b);
      }
    }
    for (const Eigen::Vector2d& t : targets_) {
      const auto [i, j] = cellOf(t);
      if (!seen[static_cast<std::size_t>(j * nx_ + i)]) return 0;
    }
    return count;
  }

  Eigen::AlignedBox2d room_;
  double radius_m_;
  std::vector<Eigen::Vector2d> targets_;
  int nx_ = 1, ny_ = 1;
  int base_free_ = 0;
};

Eigen::AlignedBox2d flat(const Eigen::AlignedBox3d& b) { return {b.min().head<2>(), b.max().head<2>()}; }

}  // namespace

TriangleMesh furnishRoom(const OfficePlan& plan, int room, const FurnitureRules& rules, geometry::SplitMix64& rng) {
  const OfficeRoom& r = plan.rooms[static_cast<std::size_t>(room)];
  const Eigen::AlignedBox2d& box = r.clear_W;
  std::vector<Eigen::AlignedBox2d> keep_out, footprints;
  std::vector<Eigen::Vector2d> targets;
  for (int d : r.doors) {
    const OfficeDoor& door = plan.doors[static_cast<std::size_t>(d)];
    const int a = door.cross_axis, b = 1 - a;
    const double inward = box.center()[a] > door.centre_W[a] ? 1.0 : -1.0;
    const double face = inward > 0.0 ? box.min()[a] : box.max()[a];
    Eigen::Vector2d lo, hi, inner;
    lo[b] = door.centre_W[b] - 0.5 * door.width_m - kDoorKeepSideM;
    hi[b] = door.centre_W[b] + 0.5 * door.width_m + kDoorKeepSideM;
    lo[a] = std::min(face, face + inward * kDoorKeepDepthM);
    hi[a] = std::max(face, face + inward * kDoorKeepDepthM);
    keep_out.emplace_back(lo, hi);
    inner[b] = door.centre_W[b];
    inner[a] = face + inward * kDoorInnerM;
    targets.push_back(inner);
  }
  TriangleMesh mesh;
  if (targets.empty()) return mesh;
  const FloorGrid grid(box, rules.body_radius_m, targets);
  const auto fits = [&](const Eigen::AlignedBox2d& f) {
    const auto hits = [&](const Eigen::AlignedBox2d& o) { return f.intersects(o); };
    if (std::any_of(keep_out.begin(), keep_out.end(), hits)) return false;
    const Eigen::AlignedBox2d grown(f.min().array() - 0.05, f.max().array() + 0.05);
    if (std::any_of(footprints.begin(), footprints.end(), [&](const auto& o) { return grown.intersects(o); })) return false;
    std::vector<Eigen::AlignedBox2d> with = footprints;
    with.push_back(f);
    return grid.connected(with);
  };

  // A table in the middle of rooms large enough to walk around it.
  const Eigen::Vector2d size = box.sizes();
  if (size.minCoeff() >= 3.6 && rng.chance(0.5)) {
    const bool along_x = size.x() >= size.y();
    const double l = rng.uniform(1.6, std::min(2.4, size.maxCoeff() - 2.0)), w = rng.uniform(0.9, 1.2);
    const Eigen::Vector2d half = along_x ? Eigen::Vector2d(0.5 * l, 0.5 * w) : Eigen::Vector2d(0.5 * w, 0.5 * l);
    const double dx = rng.uniform(-0.3, 0.3), dy = rng.uniform(-0.3, 0.3);  // one draw per statement: a fixed order
    const Eigen::Vector2d c = box.center() + Eigen::Vector2d(dx, dy);
    const Eigen::AlignedBox2d f(c - half, c + half);
    if (fits(f)) {
      footprints.push_back(f);
      mesh.append(makeBoxBetween({f.min().x(), f.min().y(), 0.71}, {f.max().x(), f.max().y(), 0.75}));
      for (int k = 0; k < 4; ++k) {
        const double x = (k & 1) ? f.max().x() - 0.1 : f.min().x() + 0.05, y = (k & 2) ? f.max().y() - 0.1 : f.min().y() + 0.05;
        mesh.append(makeBoxBetween({x, y, 0.0}, {x + 0.05, y + 0.05, 0.71}));
      }
    }
  }

  const int tries = static_cast<int>(std::lround(rules.items_per_m2 * size.prod()));
  for (int k = 0; k < tries; ++k) {
    const double kind = rng.uniform(0.0, 1.0);
    const Piece piece = kind < 0.4 ? desk(rng) : kind < 0.6 ? cabinet(rng) : kind < 0.85 ? shelf(rng) : boxStack(rng);
    for (int attempt = 0; attempt < 8; ++attempt) {
      const int side = static_cast<int>(rng.below(4));
      const double wall = side < 2 ? size.x() : size.y();
      if (piece.length_m > wall - 0.1) continue;
      const double along = rng.uniform(0.05, wall - piece.length_m - 0.05);
      const Eigen::AlignedBox2d f = flat(toWorld(box, side, along, {0.0, piece.length_m, 0.0, piece.depth_m, 0.0, 1.0}));
      if (!fits(f)) continue;
      footprints.push_back(f);
      for (const LocalBox& b : piece.boxes) {
        const Eigen::AlignedBox3d w = toWorld(box, side, along, b);
        mesh.append(makeBoxBetween(w.min(), w.max()));
      }
      break;
    }
  }
  return mesh;
}

TriangleMesh furnishHall(const Eigen::AlignedBox2d& hall_W, geometry::SplitMix64& rng) {
  TriangleMesh mesh;
  const double wall = hall_W.sizes().y();
  const double counter = rng.uniform(2.4, 3.2);
  const double at = 0.5 * (wall - counter) + rng.uniform(-0.2, 0.2) * wall;
  // Reception counter, then a sofa on each side of it, all against the -x wall.
  for (const LocalBox& b : {LocalBox{0.0, counter, 0.05, 0.8, 0.0, 1.1}, LocalBox{-0.1, counter + 0.1, 0.05, 0.85, 1.1, 1.14}}) {
    const Eigen::AlignedBox3d w = toWorld(hall_W, 2, at, b);
    mesh.append(makeBoxBetween(w.min(), w.max()));
  }
  const double sofa_low = rng.uniform(1.0, std::max(1.0, at - 3.0));
  const double sofa_high = rng.uniform(std::min(wall - 3.0, at + counter + 1.0), wall - 3.0);
  for (double sofa_at : {sofa_low, sofa_high}) {
    for (const LocalBox& b : {LocalBox{0.0, 2.0, 0.05, 0.9, 0.0, 0.45}, LocalBox{0.0, 2.0, 0.05, 0.25, 0.45, 0.85}}) {
      const Eigen::AlignedBox3d w = toWorld(hall_W, 2, sofa_at, b);
      mesh.append(makeBoxBetween(w.min(), w.max()));
    }
  }
  for (double y : {hall_W.min().y() + 0.4, hall_W.max().y() - 0.4}) {
    TriangleMesh plant = makeCylinder(0.25, 1.2, 12);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(hall_W.min().x() + 0.4, y, 0.6);
    mesh.append(plant, T);
  }
  return mesh;
}

}  // namespace murmur::scene

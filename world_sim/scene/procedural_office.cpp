#include "world_sim/scene/procedural_office.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "world_sim/scene/office_furniture.h"
#include "world_sim/scene/primitives.h"
#include "common/geometry/splitmix64.h"

namespace murmur::scene {
namespace {

/// A row of rooms along x: clear y extent, the side its corridor is on, clear x ranges of its segments.
struct Row {
  double y0 = 0.0, y1 = 0.0;
  bool corridor_north = true;
  std::vector<std::pair<double, double>> segments;
};

/// A wall box with door openings through it (full height up to the door, lintel above).
struct Wall {
  Eigen::Vector2d lo, hi;  // xy footprint
  int along = 0;           // axis the wall runs along
  std::vector<int> doors;  // indices into OfficePlan::doors
};

/// Everything generate() builds, in the order plan() draws it.
struct Layout {
  OfficePlan plan;
  std::vector<Wall> walls;
};

Eigen::AlignedBox2d rect(double x0, double y0, double x1, double y1) { return {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)}; }

/// Splits [x0, x1] into rooms of about [w_min, w_max] separated by walls of thickness t.
std::vector<std::pair<double, double>> splitRooms(double x0, double x1, double t, double w_min, double w_max, geometry::SplitMix64& rng) {
  const double length = x1 - x0;
  const int n_lo = std::max(1, static_cast<int>(std::ceil((length + t) / (w_max + t))));
  const int n_hi = std::max(n_lo, static_cast<int>(std::floor((length + t) / (w_min + t))));
  const int n = n_lo + static_cast<int>(rng.below(static_cast<std::uint64_t>(n_hi - n_lo + 1)));
  std::vector<double> weights;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += weights.emplace_back(rng.uniform(1.0, 1.5));
  std::vector<std::pair<double, double>> rooms;
  double x = x0;
  const double clear = length - (n - 1) * t;
  for (int i = 0; i < n; ++i) {
    const double w = (i + 1 == n) ? x1 - x : clear * weights[static_cast<std::size_t>(i)] / sum;
    rooms.emplace_back(x, x + w);
    x += w + t;
  }
  return rooms;
}

Layout makeLayout(const ProceduralOffice::Config& c) {
  geometry::SplitMix64 rng(c.seed);
  Layout out;
  OfficePlan& plan = out.plan;
  const double t = c.wall_thickness_m;
  const double ix0 = -0.5 * c.size_m.x() + t, ix1 = 0.5 * c.size_m.x() - t;
  const double iy0 = -0.5 * c.size_m.y() + t, iy1 = 0.5 * c.size_m.y() - t;
  const double hx1 = ix0 + c.hall_depth_m, bx0 = hx1 + t;
  plan.hall_W = rect(ix0, iy0, hx1, iy1);

  // Bands across y: south row, corridor, middle rows A and B (a spine wall between), corridor, north row.
  const double w1 = rng.uniform(c.corridor_width_min_m, c.corridor_width_max_m);
  const double w2 = rng.uniform(c.corridor_width_min_m, c.corridor_width_max_m);
  const double m1 = rng.uniform(c.middle_row_depth_min_m, c.middle_row_depth_max_m);
  const double m2 = rng.uniform(c.middle_row_depth_min_m, c.middle_row_depth_max_m);
  const double rest = (iy1 - iy0) - 5.0 * t - w1 - w2 - m1 - m2;
  const double s = 0.5 * rest + rng.uniform(-0.1, 0.1) * rest;
  Row south{iy0, iy0 + s, true, {}};
  const double c1 = south.y1 + t;
  Row mid_a{c1 + w1 + t, c1 + w1 + t + m1, false, {}};
  Row mid_b{mid_a.y1 + t, mid_a.y1 + t + m2, true, {}};
  const double c2 = mid_b.y1 + t;
  Row north{c2 + w2 + t, iy1, false, {}};
  plan.corridors_W.push_back(rect(hx1, c1, ix1, c1 + w1));
  plan.corridors_W.push_back(rect(hx1, c2, ix1, c2 + w2));

  // Cross corridors cut the middle rows into segments; the outer rows run the whole length.
  south.segments = north.segments = {{bx0, ix1}};
  const double span = ix1 - bx0, part = span / (c.cross_corridors + 1);
  double seg_x0 = bx0;
  for (int k = 0; k < c.cross_corridors; ++k) {
    const double w = rng.uniform(c.corridor_width_min_m, c.corridor_width_max_m);
    const double xc = bx0 + (k + 1) * part + rng.uniform(-0.15, 0.15) * part;
    mid_a.segments.emplace_back(seg_x0, xc - 0.5 * w - t);
    seg_x0 = xc + 0.5 * w + t;
    plan.corridors_W.push_back(rect(xc - 0.5 * w, c1 + w1, xc + 0.5 * w, c2));
    out.walls.push_back({{xc - 0.5 * w - t, mid_a.y0}, {xc - 0.5 * w, mid_b.y1}, 1, {}});
    out.walls.push_back({{xc + 0.5 * w, mid_a.y0}, {xc + 0.5 * w + t, mid_b.y1}, 1, {}});
  }
  mid_a.segments.emplace_back(seg_x0, ix1);
  mid_b.segments = mid_a.segments;

  // The hall's east wall, open where the corridors leave it.
  out.walls.push_back({{hx1, iy0}, {bx0, c1}, 1, {}});
  out.walls.push_back({{hx1, c1 + w1}, {bx0, c2}, 1, {}});
  out.walls.push_back({{hx1, c2 + w2}, {bx0, iy1}, 1, {}});

  const auto door = [&](Eigen::Vector2d centre, int cross_axis, double width, int a, int b) {
    plan.doors.push_back({centre, cross_axis, width, c.door_height_m, a, b});
    const int id = static_cast<int>(plan.doors.size()) - 1;
    plan.rooms[static_cast<std::size_t>(a)].doors.push_back(id);
    if (b >= 0) plan.rooms[static_cast<std::size_t>(b)].doors.push_back(id);
    return id;
  };
  for (const Row* row : {&south, &mid_a, &mid_b, &north}) {
    const double wall_y0 = row->corridor_north ? row->y1 : row->y0 - t;
    for (const auto& [sx0, sx1] : row->segments) {
      Wall front{{sx0 - t, wall_y0}, {sx1 + t, wall_y0 + t}, 0, {}};
      int previous = -1;
      for (const auto& [rx0, rx1] : splitRooms(sx0, sx1, t, c.room_width_min_m, c.room_width_max_m, rng)) {
        plan.rooms.push_back({rect(rx0, row->y0, rx1, row->y1), {}});
        const int room = static_cast<int>(plan.rooms.size()) - 1;
        const double dw = rng.uniform(c.door_width_min_m, c.door_width_max_m);
        const double margin = 0.2 + 0.5 * dw;
        const double dx = rx1 - rx0 > 2.0 * margin ? rng.uniform(rx0 + margin, rx1 - margin) : 0.5 * (rx0 + rx1);
        front.doors.push_back(door({dx, wall_y0 + 0.5 * t}, 1, dw, room, -1));
        if (previous >= 0) {
          Wall partition{{rx0 - t, row->y0}, {rx0, row->y1}, 1, {}};
          if (rng.chance(c.connecting_door_probability)) {
            const double cw = rng.uniform(c.door_width_min_m, c.door_width_max_m);
            const double cm = 0.2 + 0.5 * cw;
            const double cy = rng.uniform(row->y0 + cm, row->y1 - cm);
            partition.doors.push_back(door({rx0 - 0.5 * t, cy}, 0, cw, previous, room));
          }
          out.walls.push_back(std::move(partition));
        }
        previous = room;
      }
      out.walls.push_back(std::move(front));
    }
  }
  for (const auto& [sx0, sx1] : mid_a.segments) out.walls.push_back({{sx0 - t, mid_a.y1}, {sx1 + t, mid_b.y0}, 0, {}});
  return out;
}

/// The wall's boxes: solid between the openings, a lintel over each.
TriangleMesh wallMesh(const Wall& wall, const OfficePlan& plan, double height_m) {
  TriangleMesh mesh;
  const int a = wall.along;
  std::vector<std::pair<double, double>> gaps;
  for (int d : wall.doors) {
    const OfficeDoor& door = plan.doors[static_cast<std::size_t>(d)];
    gaps.emplace_back(door.centre_W[a] - 0.5 * door.width_m, door.centre_W[a] + 0.5 * door.width_m);
    Eigen::Vector3d lo(wall.lo.x(), wall.lo.y(), door.height_m), hi(wall.hi.x(), wall.hi.y(), height_m);
    lo[a] = gaps.back().first;
    hi[a] = gaps.back().second;
    mesh.append(makeBoxBetween(lo, hi));
  }
  std::sort(gaps.begin(), gaps.end());
  double from = wall.lo[a];
  gaps.emplace_back(wall.hi[a], wall.hi[a]);
  for (const auto& [g0, g1] : gaps) {
    if (g0 > from) {
      Eigen::Vector3d lo(wall.lo.x(), wall.lo.y(), 0.0), hi(wall.hi.x(), wall.hi.y(), height_m);
      lo[a] = from;
      hi[a] = g0;
      mesh.append(makeBoxBetween(lo, hi));
    }
    from = std::max(from, g1);
  }
  return mesh;
}

}  // namespace

void ProceduralOffice::Config::validate(murmur::config::Issues& issues) const {
  issues.check(wall_thickness_m >= 0.05 && wall_thickness_m <= 0.4, "wall_thickness_m", "must be in [0.05, 0.4] m");
  issues.check(slab_thickness_m > 0.0, "slab_thickness_m", "must be > 0");
  issues.check(ceiling_height_m >= 2.2 && ceiling_height_m <= 6.0, "ceiling_height_m", "must be in [2.2, 6] m");
  issues.check(door_height_m >= 1.8 && door_height_m < ceiling_height_m - 0.1, "door_height_m",
               "must be in [1.8, ceiling_height_m - 0.1)");
  issues.check(door_width_min_m >= 0.7 && door_width_min_m <= door_width_max_m, "door_width_min_m",
               "must be in [0.7, door_width_max_m]");
  issues.check(door_width_max_m <= 2.0, "door_width_max_m", "must be <= 2 m");
  issues.check(corridor_width_min_m >= 1.0 && corridor_width_min_m <= corridor_width_max_m, "corridor_width_min_m",
               "must be in [1, corridor_width_max_m]");
  issues.check(corridor_width_max_m <= 5.0, "corridor_width_max_m", "must be <= 5 m");
  issues.check(room_width_min_m >= door_width_max_m + 0.4 + 2.0 * body_radius_m && room_width_min_m <= room_width_max_m,
               "room_width_min_m", "must be in [door_width_max_m + 0.4 + 2 body_radius_m, room_width_max_m]");
  issues.check(middle_row_depth_min_m >= room_width_min_m && middle_row_depth_min_m <= middle_row_depth_max_m,
               "middle_row_depth_min_m", "must be in [room_width_min_m, middle_row_depth_max_m]");
  issues.check(cross_corridors >= 0 && cross_corridors <= 6, "cross_corridors", "must be in [0, 6]");
  issues.check(hall_depth_m >= 3.0, "hall_depth_m", "must be >= 3 m");
  issues.check(connecting_door_probability >= 0.0 && connecting_door_probability <= 1.0, "connecting_door_probability",
               "must be in [0, 1]");
  issues.check(furniture_per_m2 >= 0.0 && furniture_per_m2 <= 2.0, "furniture_per_m2", "must be in [0, 2]");
  issues.check(body_radius_m > 0.0 && body_radius_m <= 1.0, "body_radius_m", "must be in (0, 1] m");
  // The widest draws must still leave outer rows as deep as the narrowest room, and the
  // segments between cross corridors room for one room each.
  const double t = wall_thickness_m;
  const double outer = 0.5 * 0.8 * (size_m.y() - 7.0 * t - 2.0 * corridor_width_max_m - 2.0 * middle_row_depth_max_m);
  issues.check(size_m.y() <= 200.0 && outer >= room_width_min_m, "size_m",
               "y must be <= 200 m and leave outer rows of room_width_min_m beside two corridors and the middle rows");
  const double part = (size_m.x() - 3.0 * t - hall_depth_m) / (cross_corridors + 1);
  const double segment = 0.7 * part - (cross_corridors > 0 ? corridor_width_max_m + 2.0 * t : 0.0);
  issues.check(size_m.x() <= 200.0 && segment >= room_width_min_m, "size_m",
               "x must be <= 200 m and leave room_width_min_m between the hall and the cross corridors");
}

OfficePlan ProceduralOffice::plan() const { return makeLayout(config_).plan; }

World ProceduralOffice::generate() const {
  const Config& c = config_;
  const Layout layout = makeLayout(c);
  const OfficePlan& plan = layout.plan;
  const double hx = 0.5 * c.size_m.x(), hy = 0.5 * c.size_m.y(), t = c.wall_thickness_m, h = c.ceiling_height_m;
  World world;
  world.addGenerated("floor", "procedural:office_floor", makeBoxBetween({-hx, -hy, -c.slab_thickness_m}, {hx, hy, 0.0}));
  world.addGenerated("ceiling", "procedural:office_ceiling", makeBoxBetween({-hx, -hy, h}, {hx, hy, h + c.slab_thickness_m}));
  TriangleMesh exterior = makeBoxBetween({-hx, -hy, 0.0}, {hx, -hy + t, h});
  exterior.append(makeBoxBetween({-hx, hy - t, 0.0}, {hx, hy, h}));
  exterior.append(makeBoxBetween({-hx, -hy + t, 0.0}, {-hx + t, hy - t, h}));
  exterior.append(makeBoxBetween({hx - t, -hy + t, 0.0}, {hx, hy - t, h}));
  world.addGenerated("exterior_walls", "procedural:office_wall", exterior);
  TriangleMesh walls;
  for (const Wall& wall : layout.walls) walls.append(wallMesh(wall, plan, h));
  world.addGenerated("walls", "procedural:office_wall", walls);

  // Furniture draws from its own stream, so the plan does not depend on it.
  geometry::SplitMix64 rng(c.seed ^ 0xf0f1c3a5d2b4e697ULL);
  const FurnitureRules rules{c.furniture_per_m2, c.body_radius_m};
  for (std::size_t r = 0; r < plan.rooms.size(); ++r) {
    const TriangleMesh items = furnishRoom(plan, static_cast<int>(r), rules, rng);
    if (items.triangleCount() > 0) world.addGenerated("furniture_" + std::to_string(r), "procedural:furniture", items);
  }
  world.addGenerated("hall_furniture", "procedural:furniture", furnishHall(plan.hall_W, rng));
  const Eigen::AlignedBox2d& hall = plan.hall_W;
  world.start_region_W = Eigen::AlignedBox3d(Eigen::Vector3d(hall.min().x() + 1.6, hall.min().y() + 1.0, 0.0),
                                             Eigen::Vector3d(hall.max().x() - 0.8, hall.max().y() - 1.0, h));
  return world;
}

}  // namespace murmur::scene

#include "world_sim/scene/procedural_warehouse.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "world_sim/scene/primitives.h"
#include "common/geometry/splitmix64.h"

namespace murmur::scene {
namespace {

/// Row and segment positions shared by generate() and aisles().
struct Layout {
  double inner_x0, inner_x1, inner_y0, inner_y1;  // inside faces of the walls
  double rows_x0, rows_x1;                        // x extent of the shelving
  std::vector<double> row_y0;                     // low y edge of each row
  std::vector<std::pair<double, double>> segments;  // x extents of the segments of a row
};

Layout makeLayout(const ProceduralWarehouse::Config& c) {
  Layout l;
  l.inner_x0 = -0.5 * c.size_m.x() + c.wall_thickness_m;
  l.inner_x1 = 0.5 * c.size_m.x() - c.wall_thickness_m;
  l.inner_y0 = -0.5 * c.size_m.y() + c.wall_thickness_m;
  l.inner_y1 = 0.5 * c.size_m.y() - c.wall_thickness_m;
  const bool end_zone = c.offices || c.mezzanine;
  l.rows_x0 = l.inner_x0 + c.perimeter_aisle_m;
  l.rows_x1 = l.inner_x1 - c.perimeter_aisle_m - (end_zone ? c.end_zone_depth_m : 0.0);
  const double usable_y = (l.inner_y1 - l.inner_y0) - 2.0 * c.perimeter_aisle_m;
  const double pitch = c.shelf_depth_m + c.aisle_width_m;
  const int rows = std::max(0, static_cast<int>(std::floor((usable_y + c.aisle_width_m) / pitch)));
  const double block = rows * pitch - c.aisle_width_m;
  for (int i = 0; i < rows; ++i) l.row_y0.push_back(-0.5 * block + i * pitch);
  const double length = l.rows_x1 - l.rows_x0;
  if (length > c.bay_length_m) {
    const int n = std::max(1, static_cast<int>(std::ceil((length + c.cross_aisle_m) /
                                                         (c.row_segment_length_m + c.cross_aisle_m))));
    const double seg = (length - (n - 1) * c.cross_aisle_m) / n;
    for (int k = 0; k < n; ++k) {
      const double x0 = l.rows_x0 + k * (seg + c.cross_aisle_m);
      l.segments.emplace_back(x0, x0 + seg);
    }
  }
  return l;
}

/// One shelf segment: uprights, a board per level, boxes on the boards.
TriangleMesh shelf(const ProceduralWarehouse::Config& c, double x0, double x1, double y0, geometry::SplitMix64& rng) {
  TriangleMesh mesh;
  constexpr double kPost = 0.08, kBoard = 0.04;
  const double y1 = y0 + c.shelf_depth_m;
  const int bays = std::max(1, static_cast<int>(std::lround((x1 - x0) / c.bay_length_m)));
  const double bay = (x1 - x0) / bays;
  for (int b = 0; b <= bays; ++b) {
    const double x = std::clamp(x0 + b * bay, x0 + 0.5 * kPost, x1 - 0.5 * kPost);
    for (double y : {y0 + 0.5 * kPost, y1 - 0.5 * kPost}) {
      mesh.append(makeBoxBetween({x - 0.5 * kPost, y - 0.5 * kPost, 0.0}, {x + 0.5 * kPost, y + 0.5 * kPost, c.shelf_height_m}));
    }
  }
  const double gap = c.shelf_height_m / c.shelf_levels;
  for (int k = 0; k < c.shelf_levels; ++k) {
    const double z = 0.15 + k * gap;
    mesh.append(makeBoxBetween({x0, y0, z}, {x1, y1, z + kBoard}));
    for (int b = 0; b < bays; ++b) {
      if (!rng.chance(c.box_fill_probability)) continue;
      double x = x0 + b * bay + kPost;
      const double bay_end = x0 + (b + 1) * bay - kPost;
      while (x < bay_end - 0.3) {
        const double w = std::min(rng.uniform(0.3, 1.1), bay_end - x);
        const double d = rng.uniform(0.5, c.shelf_depth_m - 0.1);
        const double h = rng.uniform(0.2, std::max(0.25, std::min(1.0, gap - kBoard - 0.15)));
        const double yc = rng.uniform(y0 + 0.05 + 0.5 * d, y1 - 0.05 - 0.5 * d);
        mesh.append(makeBoxBetween({x, yc - 0.5 * d, z + kBoard}, {x + w, yc + 0.5 * d, z + kBoard + h}));
        x += w + rng.uniform(0.05, 0.3);
      }
    }
  }
  return mesh;
}

void addOfficesAndMezzanine(const ProceduralWarehouse::Config& c, const Layout& l, World& world) {
  const double zx0 = l.inner_x1 - c.end_zone_depth_m, zx1 = l.inner_x1;
  constexpr double kWall = 0.1, kDoor = 1.0, kDoorHeight = 2.1;
  if (c.offices) {
    const int rooms = std::max(1, static_cast<int>((l.inner_y1 - l.inner_y0) / 6.0));
    const double w = (l.inner_y1 - l.inner_y0) / rooms;
    for (int r = 0; r < rooms; ++r) {
      const double y0 = l.inner_y0 + r * w, y1 = y0 + w, yc = 0.5 * (y0 + y1), h = c.office_height_m;
      TriangleMesh room;
      // Front wall (facing -x) with a door in the middle, plus side walls between rooms.
      room.append(makeBoxBetween({zx0, y0, 0.0}, {zx0 + kWall, yc - 0.5 * kDoor, h}));
      room.append(makeBoxBetween({zx0, yc + 0.5 * kDoor, 0.0}, {zx0 + kWall, y1, h}));
      room.append(makeBoxBetween({zx0, yc - 0.5 * kDoor, kDoorHeight}, {zx0 + kWall, yc + 0.5 * kDoor, h}));
      if (r > 0) room.append(makeBoxBetween({zx0, y0, 0.0}, {zx1, y0 + kWall, h}));
      world.addGenerated("office_" + std::to_string(r), "procedural:office", room);
    }
  }
  if (c.mezzanine) {
    TriangleMesh mezz = makeBoxBetween({zx0, l.inner_y0, c.office_height_m}, {zx1, l.inner_y1, c.office_height_m + 0.2});
    mezz.append(makeBoxBetween({zx0, l.inner_y0, c.office_height_m + 1.0}, {zx0 + 0.05, l.inner_y1, c.office_height_m + 1.1}));
    if (!c.offices) {
      for (double y = l.inner_y0 + 0.5; y < l.inner_y1; y += 5.0) {
        mezz.append(makeBoxBetween({zx0, y - 0.1, 0.0}, {zx0 + 0.2, y + 0.1, c.office_height_m}));
      }
    }
    world.addGenerated("mezzanine", "procedural:mezzanine", mezz);
  }
}

}  // namespace

void ProceduralWarehouse::Config::validate(murmur::config::Issues& issues) const {
  issues.check(size_m.x() >= 10.0 && size_m.x() <= 200.0, "size_m", "x must be in [10, 200] m");
  issues.check(size_m.y() >= 10.0 && size_m.y() <= 200.0, "size_m", "y must be in [10, 200] m");
  issues.check(size_m.z() >= 3.0 && size_m.z() <= 30.0, "size_m", "z must be in [3, 30] m");
  issues.check(wall_thickness_m > 0.0, "wall_thickness_m", "must be > 0");
  issues.check(perimeter_aisle_m >= 0.0, "perimeter_aisle_m", "must be >= 0");
  issues.check(aisle_width_m > 2.0 * clutter_max_size_m, "aisle_width_m", "must exceed 2 * clutter_max_size_m");
  issues.check(cross_aisle_m > 0.0, "cross_aisle_m", "must be > 0");
  issues.check(row_segment_length_m > bay_length_m, "row_segment_length_m", "must exceed bay_length_m");
  issues.check(shelf_depth_m >= 0.7, "shelf_depth_m", "must be >= 0.7");
  issues.check(shelf_height_m > 0.5 && shelf_height_m < size_m.z(), "shelf_height_m", "must be in (0.5, size_m.z)");
  issues.check(shelf_levels >= 1 && shelf_levels <= 10, "shelf_levels", "must be in [1, 10]");
  issues.check(bay_length_m >= 0.5, "bay_length_m", "must be >= 0.5");
  issues.check(box_fill_probability >= 0.0 && box_fill_probability <= 1.0, "box_fill_probability", "must be in [0, 1]");
  issues.check(pillar_spacing_m >= 0.0, "pillar_spacing_m", "must be >= 0");
  issues.check(pillar_size_m > 0.0 && pillar_size_m <= shelf_depth_m, "pillar_size_m", "must be in (0, shelf_depth_m]");
  issues.check(clutter_count >= 0, "clutter_count", "must be >= 0");
  issues.check(clutter_max_size_m >= 0.3, "clutter_max_size_m", "must be >= 0.3");
  issues.check(end_zone_depth_m > 1.0, "end_zone_depth_m", "must be > 1");
  issues.check(office_height_m > 2.2 && office_height_m < size_m.z() - 0.5, "office_height_m",
               "must be in (2.2, size_m.z - 0.5)");
}

World ProceduralWarehouse::generate() const {
  const Config& c = config_;
  const Layout l = makeLayout(c);
  geometry::SplitMix64 rng(c.seed);
  World world;
  const double hx = 0.5 * c.size_m.x(), hy = 0.5 * c.size_m.y(), h = c.size_m.z(), t = c.wall_thickness_m;
  world.addGenerated("floor", "procedural:floor", makeBoxBetween({-hx, -hy, -0.1}, {hx, hy, 0.0}));
  TriangleMesh walls = makeBoxBetween({-hx, -hy, 0.0}, {hx, -hy + t, h});
  walls.append(makeBoxBetween({-hx, hy - t, 0.0}, {hx, hy, h}));
  walls.append(makeBoxBetween({-hx, -hy + t, 0.0}, {-hx + t, hy - t, h}));
  walls.append(makeBoxBetween({hx - t, -hy + t, 0.0}, {hx, hy - t, h}));
  world.addGenerated("walls", "procedural:walls", walls);
  if (c.roof) world.addGenerated("roof", "procedural:roof", makeBoxBetween({-hx, -hy, h - 0.2}, {hx, hy, h}));

  for (std::size_t i = 0; i < l.row_y0.size(); ++i) {
    for (std::size_t s = 0; s < l.segments.size(); ++s) {
      const auto [x0, x1] = l.segments[s];
      world.addGenerated("shelf_" + std::to_string(i) + "_" + std::to_string(s), "procedural:shelf",
                     shelf(c, x0, x1, l.row_y0[i], rng));
      if (c.pillar_spacing_m <= 0.0) continue;
      const double yc = l.row_y0[i] + 0.5 * c.shelf_depth_m, p = 0.5 * c.pillar_size_m;
      TriangleMesh pillars;
      for (double x = x0 + 0.5 * c.pillar_spacing_m; x < x1 - p; x += c.pillar_spacing_m) {
        pillars.append(makeBoxBetween({x - p, yc - p, 0.0}, {x + p, yc + p, h}));
      }
      if (pillars.triangleCount() > 0) {
        world.addGenerated("pillars_" + std::to_string(i) + "_" + std::to_string(s), "procedural:pillar", pillars);
      }
    }
  }
  if (c.offices || c.mezzanine) addOfficesAndMezzanine(c, l, world);

  // Loose items stand against an aisle edge (or the wall), never on an aisle's centre band.
  const std::vector<Aisle> corridors = aisles();
  for (int k = 0; k < c.clutter_count && !corridors.empty(); ++k) {
    const Aisle& a = corridors[rng.next() % corridors.size()];
    const double size = rng.uniform(0.3, c.clutter_max_size_m), height = rng.uniform(0.3, 1.5);
    const double x = rng.uniform(std::min(a.start_W.x(), a.end_W.x()) + 0.5, std::max(a.start_W.x(), a.end_W.x()) - 0.5);
    const double half_width = 0.5 * (a.clear_width_m + 2.0 * c.clutter_max_size_m);
    const double side = rng.chance(0.5) ? 1.0 : -1.0;
    const double y = a.start_W.y() + side * (half_width - 0.5 * c.clutter_max_size_m);
    TriangleMesh item;
    if (rng.chance(0.3)) {
      item = makeCylinder(0.5 * size, height, 16);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(x, y, 0.5 * height);
      item.transform(T);
    } else {
      item = makeBoxBetween({x - 0.5 * size, y - 0.5 * size, 0.0}, {x + 0.5 * size, y + 0.5 * size, height});
    }
    world.addGenerated("clutter_" + std::to_string(k), "procedural:clutter", item);
  }
  return world;
}

std::vector<Aisle> ProceduralWarehouse::aisles() const {
  const Config& c = config_;
  const Layout l = makeLayout(c);
  std::vector<Aisle> out;
  if (l.row_y0.empty() || l.segments.empty()) return out;
  const double x0 = l.rows_x0, x1 = l.rows_x1, clear_between = c.aisle_width_m - 2.0 * c.clutter_max_size_m;
  for (std::size_t i = 0; i + 1 < l.row_y0.size(); ++i) {
    const double y = l.row_y0[i] + c.shelf_depth_m + 0.5 * c.aisle_width_m;
    out.push_back({{x0, y, 0.0}, {x1, y, 0.0}, clear_between});
  }
  // Perimeter aisles along the first and last rows (between the shelving and the walls).
  const double band = l.row_y0.front() - l.inner_y0;
  if (band > 2.0 * c.clutter_max_size_m) {
    const double clear = band - 2.0 * c.clutter_max_size_m;
    out.push_back({{x0, l.inner_y0 + 0.5 * band, 0.0}, {x1, l.inner_y0 + 0.5 * band, 0.0}, clear});
    out.push_back({{x0, l.inner_y1 - 0.5 * band, 0.0}, {x1, l.inner_y1 - 0.5 * band, 0.0}, clear});
  }
  return out;
}

}  // namespace murmur::scene

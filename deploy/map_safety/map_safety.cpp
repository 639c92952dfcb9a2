#include "deploy/map_safety/map_safety.h"

#include <algorithm>
#include <cassert>

#include "robot_agent/planning/geofence.h"
#include "robot_agent/planning/grid_snapshot_builder.h"

namespace murmur::map_safety {

SafetyCounts& SafetyCounts::operator+=(const SafetyCounts& other) {
  counted += other.counted;
  free += other.free;
  free_in_surface += other.free_in_surface;
  free_in_solid += other.free_in_solid;
  safe += other.safe;
  colliding_safe += other.colliding_safe;
  colliding_safe_in_solid += other.colliding_safe_in_solid;
  unknown += other.unknown;
  unknown_open += other.unknown_open;
  return *this;
}

bool MapSafety::Config::hasFence() const { return planning::hasGeofence(fence_min_m, fence_max_m); }

void MapSafety::Config::validate(config::Issues& issues) const {
  issues.nested("grid", grid);
  issues.nested("mc", mc);
  issues.nested("safe", safe);
  issues.nested("body", body);
  const bool off = (fence_min_m.array() > fence_max_m.array()).all();
  issues.check(hasFence() || off, "fence_max_m", "must be >= fence_min_m on every axis (or min > max on all: no fence)");
  const int smallest = std::min({grid.size_x_cells, grid.size_y_cells, grid.size_z_cells});
  issues.check(smallest * grid.resolution_m > 2.0 * marginM(), "grid",
               "must be larger than twice safe.collision_radius_m plus a cell on every axis (else no cell is counted)");
}

MapSafety::MapSafety(const scene::TriangleMesh& mesh_W, const Config& config)
    : config_(config), checker_(mesh_W, config.body), solids_(mesh_W) {
  [[maybe_unused]] const bool valid = [this] {
    config::Issues issues;
    config_.validate(issues);
    return issues.empty();
  }();
  assert(valid);
}

BoxReport MapSafety::measureBox(const mapping::GmmStore& store, const Eigen::Vector3d& centre_W, int list) const {
  BoxReport out;
  out.centre_W = centre_W;
  mapping::OccupancyGrid grid(config_.grid, centre_W.cast<float>());
  out.traced = mapping::McRayTracer(config_.mc).traceCells(store, grid.box(), config_.seed, grid);
  planning::GridSnapshot snapshot = planning::GridSnapshotBuilder(config_.grid).build(grid);
  planning::fenceOutside(snapshot, config_.fence_min_m, config_.fence_max_m);
  planning::SafeSet safe(config_.safe);
  safe.update(snapshot);
  const std::vector<std::uint8_t> solid = solids_.cellMask(snapshot.origin_W, snapshot.resolution_m, snapshot.dims);

  const double body_m = checker_.config().radius_m;
  const double half_cell_m = 0.5 * snapshot.resolution_m;
  const Eigen::Vector3d lo = snapshot.origin_W.array() + config_.marginM();
  const Eigen::Vector3d hi = (snapshot.origin_W + snapshot.dims.cast<double>() * snapshot.resolution_m).array() - config_.marginM();
  SafetyCounts& n = out.counts;
  for (std::int64_t i = 0; i < snapshot.size(); ++i) {
    const Eigen::Vector3i ijk = snapshot.unlinear(i);
    const Eigen::Vector3d c = snapshot.cellCenter_W(ijk);
    if (!planning::insideGeofence(snapshot, ijk, config_.fence_min_m, config_.fence_max_m) || (c.array() < lo.array()).any() ||
        (c.array() > hi.array()).any())
      continue;
    ++n.counted;
    const float p = snapshot.occupancy[static_cast<std::size_t>(i)];
    const bool free = p <= config_.safe.free_max_probability;
    const bool is_safe = safe.isSafeCell(i);
    const bool in_solid = solid[static_cast<std::size_t>(i)] != 0;
    if (p == 0.5F) {
      ++n.unknown;
      n.unknown_open += !in_solid && checker_.clearance(c, snapshot.resolution_m) >= half_cell_m ? 1 : 0;
    }
    if (!free && !is_safe) continue;
    const double truth = checker_.clearance(c, body_m + snapshot.resolution_m);
    if (free) {
      ++n.free;
      n.free_in_surface += truth < half_cell_m ? 1 : 0;
      n.free_in_solid += in_solid ? 1 : 0;
    }
    if (!is_safe) continue;
    ++n.safe;
    if (truth > body_m && !in_solid) continue;
    ++n.colliding_safe;
    n.colliding_safe_in_solid += in_solid ? 1 : 0;
    if (static_cast<int>(out.listed.size()) < list) out.listed.push_back({c, p, safe.distance_m(i), truth, in_solid});
  }
  out.centre = {centre_W, safe.clearance_m(centre_W), checker_.clearance(centre_W, 2.0), solids_.contains(centre_W)};
  return out;
}

Report MapSafety::measure(const mapping::GmmStore& store, const Request& request,
                          const std::function<void(const BoxReport&, std::size_t, std::size_t)>& on_box) const {
  Report out;
  out.components = store.size();
  std::vector<Eigen::Vector3d> centres = request.at_W;
  out.at_boxes = centres.size();
  if (request.tile)
    for (const Eigen::Vector3d& c : tileFence()) centres.push_back(c);
  for (std::size_t b = 0; b < centres.size(); ++b) {
    out.boxes.push_back(measureBox(store, centres[b], request.list));
    out.total += out.boxes.back().counts;
    if (on_box) on_box(out.boxes.back(), b, centres.size());
  }
  for (const Eigen::Vector3d& p : request.blame_W)
    out.blames.push_back({p, blameCell(store, config_.mc, config_.grid.resolution_m, config_.seed, p)});
  return out;
}

std::vector<Eigen::Vector3d> MapSafety::tileFence() const {
  std::vector<Eigen::Vector3d> centres;
  if (!config_.hasFence()) return centres;
  const Eigen::Vector3d edge =
      Eigen::Vector3d(config_.grid.size_x_cells, config_.grid.size_y_cells, config_.grid.size_z_cells) * config_.grid.resolution_m;
  const Eigen::Vector3d inner = edge.array() - 2.0 * config_.marginM();
  const Eigen::Vector3d& lo = config_.fence_min_m;
  const Eigen::Vector3d& hi = config_.fence_max_m;
  for (double z = lo.z() + 0.5 * inner.z(); z - 0.5 * inner.z() < hi.z(); z += inner.z())
    for (double y = lo.y() + 0.5 * inner.y(); y - 0.5 * inner.y() < hi.y(); y += inner.y())
      for (double x = lo.x() + 0.5 * inner.x(); x - 0.5 * inner.x() < hi.x(); x += inner.x()) centres.emplace_back(x, y, z);
  return centres;
}

}  // namespace murmur::map_safety

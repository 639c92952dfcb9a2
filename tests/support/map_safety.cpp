#include "tests/support/map_safety.h"

#include <algorithm>
#include <cmath>

#include "robot_agent/planning/grid_snapshot_builder.h"

namespace murmur::testing {
namespace {

bool insideFence(const MapSafetyConfig& config, const Eigen::Vector3d& c) {
  return !config.hasFence() ||
         ((c.array() >= config.fence_min_m.array()).all() && (c.array() <= config.fence_max_m.array()).all());
}

// True if the segment a -> b meets the closed box [lo, hi] (slab method).
bool segmentMeetsBox(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  float t0 = 0.0F, t1 = 1.0F;
  for (int i = 0; i < 3; ++i) {
    const float d = b[i] - a[i];
    if (std::abs(d) < 1e-12F) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    float ta = (lo[i] - a[i]) / d, tb = (hi[i] - a[i]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::vector<CellBlame> blameCell(const mapping::GmmStore& store, const MapSafetyConfig& config, const Eigen::Vector3d& p_W) {
  const float res = config.grid.resolution_m;
  const Eigen::Vector3f lo = (p_W.cast<float>() / res).array().floor().matrix() * res;
  const Eigen::Vector3f hi = lo.array() + res;
  std::vector<const mapping::GmmStore::Entry*> entries;
  store.queryBeamBox(mapping::Aabb{lo, hi}, entries);
  const mapping::McRayTracer tracer(config.mc);
  std::vector<CellBlame> out;
  std::vector<Eigen::Vector3f> samples;
  for (const mapping::GmmStore::Entry* e : entries) {
    const mapping::GaussianComponent& c = e->component;
    samples.clear();
    tracer.sample(c, config.seed, samples);
    CellBlame blame{c, 0, 0};
    for (const Eigen::Vector3f& s : samples) {
      if (!segmentMeetsBox(c.origin_W, s, lo, hi)) continue;
      const bool ends_here = (s.array() >= lo.array()).all() && (s.array() < hi.array()).all();
      (ends_here && c.in_range ? blame.hits : blame.misses) += 1;
    }
    if (blame.misses + blame.hits > 0) out.push_back(blame);
  }
  std::sort(out.begin(), out.end(), [](const CellBlame& a, const CellBlame& b) {
    return a.misses != b.misses ? a.misses > b.misses : a.component.id.value < b.component.id.value;
  });
  return out;
}

MapSafetyBox measureMapSafety(const mapping::GmmStore& store, const motion::CollisionChecker& checker,
                              const MapSafetyConfig& config, const Eigen::Vector3d& centre_W, int list) {
  MapSafetyBox out;
  out.centre_W = centre_W;
  mapping::OccupancyGrid grid(config.grid, centre_W.cast<float>());
  out.traced = mapping::McRayTracer(config.mc).traceCells(store, grid.box(), config.seed, grid);
  planning::GridSnapshot snapshot = planning::GridSnapshotBuilder(config.grid).build(grid);
  for (std::int64_t i = 0; i < snapshot.size(); ++i)  // as PlanningNode::fenceOutside
    if (!insideFence(config, snapshot.cellCenter_W(snapshot.unlinear(i)))) snapshot.occupancy[static_cast<std::size_t>(i)] = 1.0F;
  planning::SafeSet safe(config.safe);
  safe.update(snapshot);

  const double body_m = checker.config().radius_m;
  const double half_cell_m = 0.5 * config.grid.resolution_m;
  const Eigen::Vector3d lo = snapshot.origin_W.array() + config.marginM();
  const Eigen::Vector3d hi = (snapshot.origin_W + snapshot.dims.cast<double>() * snapshot.resolution_m).array() - config.marginM();
  for (std::int64_t i = 0; i < snapshot.size(); ++i) {
    const Eigen::Vector3d c = snapshot.cellCenter_W(snapshot.unlinear(i));
    if (!insideFence(config, c) || (c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
    ++out.counted;
    const float p = snapshot.occupancy[static_cast<std::size_t>(i)];
    const bool free = p <= config.safe.free_max_probability;
    const bool is_safe = safe.isSafeCell(i);
    if (!free && !is_safe) continue;
    const double truth = checker.clearance(c, body_m + config.grid.resolution_m);
    if (free) {
      ++out.free;
      out.free_in_surface += truth < half_cell_m ? 1 : 0;
    }
    if (is_safe && truth <= body_m) {
      ++out.colliding_safe;
      if (static_cast<int>(out.listed.size()) < list) out.listed.push_back({c, p, safe.distance_m(i), truth});
    }
    out.safe += is_safe ? 1 : 0;
  }
  out.believed_clearance_m = safe.clearance_m(centre_W);
  out.true_clearance_m = checker.clearance(centre_W, 2.0);
  return out;
}

std::vector<Eigen::Vector3d> tileFence(const MapSafetyConfig& config) {
  std::vector<Eigen::Vector3d> centres;
  if (!config.hasFence()) return centres;
  const Eigen::Vector3d edge = Eigen::Vector3d(config.grid.size_x_cells, config.grid.size_y_cells, config.grid.size_z_cells) *
                               config.grid.resolution_m;
  const Eigen::Vector3d inner = edge.array() - 2.0 * config.marginM();
  const Eigen::Vector3d& lo = config.fence_min_m;
  const Eigen::Vector3d& hi = config.fence_max_m;
  for (double z = lo.z() + 0.5 * inner.z(); z - 0.5 * inner.z() < hi.z(); z += inner.z())
    for (double y = lo.y() + 0.5 * inner.y(); y - 0.5 * inner.y() < hi.y(); y += inner.y())
      for (double x = lo.x() + 0.5 * inner.x(); x - 0.5 * inner.x() < hi.x(); x += inner.x()) centres.emplace_back(x, y, z);
  return centres;
}

}  // namespace murmur::testing

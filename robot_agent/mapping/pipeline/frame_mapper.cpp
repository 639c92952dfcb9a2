#include "robot_agent/mapping/pipeline/frame_mapper.h"

#include <algorithm>
#include <cassert>

#include "common/wire/map_wire.h"
#include "robot_agent/mapping/gmm/gmm_codec.h"
#include "robot_agent/mapping/grid/beam_batch.h"
#include "robot_agent/mapping/pipeline/component_quantizer.h"

namespace murmur::mapping {
namespace {

constexpr std::size_t kBytesPerPoint = wire::kPointBytes;  // the counterfactual point stream
constexpr std::size_t kBytesPerOrigin = wire::kOriginBytes;  // one sensor origin per frame
constexpr std::size_t kBytesPerWireComponent = wire::kComponentBytes;
constexpr std::size_t kBytesPerSupportUpdate = wire::kSupportBytes;

[[maybe_unused]] config::Issues validated(const FrameMapper::Config& config) {
  config::Issues issues;
  config.validate(issues);
  return issues;
}

}  // namespace

void FrameMapper::Config::validate(config::Issues& issues) const {
  issues.nested("points", points);
  issues.nested("grid", grid);
  issues.nested("store", store);
  issues.nested("mc", mc);
  issues.nested("novelty", novelty);
  issues.nested("updater", updater);
  issues.nested("em", em);
  // The store's index must reach every candidate and every sampled beam.
  issues.check(updater.d_ll <= store.sigma_extent * store.sigma_extent, "updater.d_ll",
               "must be <= store.sigma_extent^2");
  issues.check(mc.truncate_sigma <= store.sigma_extent, "mc.truncate_sigma", "must be <= store.sigma_extent");
}

FrameMapper::FrameMapper(const Config& config, std::uint16_t robot, std::uint16_t incarnation, TimeSource now_s)
    : config_(config),
      now_s_(std::move(now_s)),
      ids_(robot, incarnation),
      to_points_(config.points),
      grid_(config.grid, Eigen::Vector3f::Zero()),
      tracer_(config.mc),
      novelty_(config.novelty),
      updater_(config.updater),
      fitter_(config.em) {
  assert(validated(config).empty());
}

FrameResult FrameMapper::process(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W,
                                 std::uint64_t seed, const GmmStore& store) {
  FrameResult result;
  FrameStats& stats = result.stats;
  FrameTimings& t = stats.timings;
  const double t_start = now();
  double t_prev = t_start;
  const auto lap = [&](double& slot) {
    const double t_now = now();
    slot = t_now - t_prev;
    t_prev = t_now;
  };
  stats.raw_depth_bytes = static_cast<std::size_t>(std::max(0, image.camera.width)) *
                          static_cast<std::size_t>(std::max(0, image.camera.height)) * sizeof(std::uint16_t);

  // 1. Depth image -> points (no-return beams at max range).
  const DepthToPoints::Status converted = to_points_.convert(image, cloud_);
  lap(t.points_s);

  // 2. Slide the grid; refill the exposed slabs from the GMM (Sec. IV-B1, Fig. 3).
  const SlideResult slide = slideTo(robot_position_W, seed, store);
  stats.slab_cells_refilled = slide.cells_refilled;
  stats.mc_components = slide.mc.components;
  stats.mc_samples = slide.mc.beams;
  lap(t.slide_s);
  if (converted != DepthToPoints::Status::kOk) {
    result.status = FrameResult::Status::kBadFrame;
    stats.store_components = store.size();
    t.total_s = now() - t_start;
    return result;
  }
  stats.points_in = cloud_.size();
  stats.points_in_range = cloud_.countInRange();
  const BeamBatch beams{cloud_.origin_W, cloud_.points_W, cloud_.in_range};

  // 3. Point novelty against the pre-frame grid and the whole frame into the grid, by default in
  //    one walk per beam (the same as NoveltyFilter::evaluate, then OccupancyGrid::integrate, bit
  //    for bit, at about 60 % of the cost: tests/robot_agent/mapping/update, docs/performance.md).
  NoveltyFilter::Result novel;
  if (config_.one_walk) {
    grid_.integrateWithChanges(beams, changes_);
    lap(t.integrate_s);
    novel = novelty_.select(changes_);
    lap(t.novelty_s);
  } else {
    novel = novelty_.evaluate(grid_, beams);
    lap(t.novelty_s);
    grid_.integrate(beams);
    lap(t.integrate_s);
  }
  stats.novel = novel.novel.size();
  stats.novel_points_bytes = stats.novel == 0 ? 0 : kBytesPerPoint * stats.novel + kBytesPerOrigin;

  // 4. Component updates: novel points the GMM already models raise supports (Sec. IV-B3).
  ComponentUpdater::Result updated = updater_.match(beams, novel.novel, novel.free_space, store);
  stats.matched = updated.matched_points;
  result.support_increments = std::move(updated.raised);
  stats.support_updates = result.support_increments.size();
  lap(t.update_s);

  // 5. EM on the rest, returns and no-return beams fitted separately (Sec. IV-A).
  gatherUnmatched(updated.unmatched);
  stats.em_points = unmatched_.size();
  fitted_.clear();
  if (!unmatched_.points_W.empty()) {
    const GmmFitter::FrameStats em = fitter_.fit(unmatched_, fitted_);
    stats.em_iterations = em.in_range.iterations + em.out_of_range.iterations;
  }
  lap(t.em_s);

  // 6. Snap to wire precision (every robot then holds bit-identical components), ids.
  result.added.reserve(fitted_.size());
  for (const GaussianComponent& c : fitted_) {
    std::optional<GaussianComponent> snapped = component_quantizer::snap(c);
    if (!snapped) {
      ++stats.dropped_unrepresentable;
      continue;
    }
    snapped->id = ids_.next();
    if (!GmmStore::isValid(*snapped)) {
      ++stats.dropped_unrepresentable;  // valid on the wire but not for the store: same fate
      continue;
    }
    result.added.push_back(*snapped);
  }
  stats.new_components = result.added.size();
  stats.store_components = store.size() + result.added.size();
  stats.map_file_bytes = gmm_codec::encodedBytes(stats.store_components);
  stats.map_wire_bytes = kBytesPerWireComponent * stats.store_components;
  stats.delta_bytes =
      kBytesPerWireComponent * stats.new_components + kBytesPerSupportUpdate * stats.support_updates;
  lap(t.insert_s);
  t.total_s = t_prev - t_start;
  return result;
}

SlideResult FrameMapper::slideTo(const Eigen::Vector3d& robot_position_W, std::uint64_t seed, const GmmStore& store) {
  SlideResult result;
  const ExposedSlabs slabs = grid_.moveTo(robot_position_W.cast<float>());
  for (int i = 0; i < slabs.count; ++i) result.cells_refilled += slabs.boxes[static_cast<std::size_t>(i)].volume();
  result.mc = tracer_.traceExposed(store, slabs, seed, grid_);
  return result;
}

void FrameMapper::gatherUnmatched(std::span<const std::uint32_t> unmatched) {
  unmatched_.clear();
  unmatched_.origin_W = cloud_.origin_W;
  unmatched_.width = cloud_.width;
  unmatched_.height = cloud_.height;
  for (const std::uint32_t i : unmatched) {
    unmatched_.points_W.push_back(cloud_.points_W[i]);
    unmatched_.pixels.push_back(cloud_.pixels[i]);
    unmatched_.in_range.push_back(cloud_.in_range[i]);
  }
}

TraceResult FrameMapper::traceNew(std::span<const GaussianComponent> components, std::uint64_t seed) {
  const Aabb box_W = Aabb::ofCells(grid_.box(), grid_.config().resolution_m);
  std::vector<GaussianComponent> to_trace;
  for (const GaussianComponent& c : components)
    if (GmmStore::beamBox(c, config_.store.sigma_extent).intersects(box_W)) to_trace.push_back(c);
  // Id order, as traceExposed uses: the grid then holds what a fresh rebuild would give.
  std::sort(to_trace.begin(), to_trace.end(),
            [](const GaussianComponent& a, const GaussianComponent& b) { return a.id < b.id; });
  const McRayTracer::Stats mc = tracer_.traceComponents(to_trace, seed, grid_);
  return {to_trace.size(), mc.beams};
}

void FrameMapper::traceRaise(const GaussianComponent& component, float from, std::uint64_t seed) {
  if (component.support > from && GmmStore::beamBox(component, config_.store.sigma_extent)
                                      .intersects(Aabb::ofCells(grid_.box(), grid_.config().resolution_m)))
    tracer_.traceSupportRaise(component, from, seed, grid_);
}

}  // namespace murmur::mapping

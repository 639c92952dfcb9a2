// Per-frame mapping step (FrameMapper::process) on rendered frames of the AWS small warehouse,
// and the size of the resulting GMM versus an OctoMap of the same frames. docs/benchmarks/mapping_pipeline.md.
//
// The machine is shared: every figure is thread CPU time (CLOCK_THREAD_CPUTIME_ID), injected as
// the pipeline's time source, so the per-step split is CPU time too.

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include "robot_agent/mapping/gmm/gmm_codec.h"
#include "robot_agent/mapping/pipeline/solo_map.h"
#include "tests/support/shared_data.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/world_config.h"

namespace murmur::mapping {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSpeedMps = 1.0;
constexpr double kRateHz = 10.0;
constexpr double kOctomapResolutionM = 0.1;
constexpr std::uint64_t kSeed = 1;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Frame {
  Eigen::Isometry3d T_W_C;
  Eigen::Vector3d body_W;
  std::vector<std::uint16_t> depth_mm;
};

struct Scene {
  render::CameraModel camera;  // the default scenario's camera: 160x120, 90 deg, 10 m
  std::vector<Frame> aisle;    // straight aisle at 1 m/s, 10 Hz
  std::vector<Frame> tour;     // two aisles up and down, plus turns on the spot
  bool ok = false;

  sensor::DepthImage view(const Frame& f) const { return {camera, f.depth_mm, f.T_W_C}; }
};

Scene makeScene(double max_range_m, bool with_tour) {
  Scene out;
  const std::string path = testing::sharedDataDir() + "/worlds/aws_small_warehouse/worlds/small_warehouse.world";
  if (!std::filesystem::exists(path)) return out;
  scene::WorldConfig wc;
  wc.kind = scene::WorldKind::kSdf;
  wc.path = path;
  const scene::World world = scene::loadWorld(wc);
  const render::DepthRenderer renderer(world.mesh, render::DepthRenderer::Config{});
  render::CameraModel::Config camera;
  camera.max_range_m = max_range_m;
  out.camera = render::CameraModel::fromConfig(camera);
  const auto render = [&](const Eigen::Vector3d& p, double yaw) {
    Frame f;
    f.body_W = p;
    f.T_W_C = render::bodyPose(p, yaw) * out.camera.T_B_C;
    f.depth_mm.assign(out.camera.pixelCount(), 0);
    renderer.render(out.camera, f.T_W_C, f.depth_mm);
    return f;
  };
  // Free aisles found with CollisionChecker clearance: x = 0.75 and x = -3.5, y -8 .. 7, z 1.2.
  const double step_m = kSpeedMps / kRateHz;
  for (double y = -8.0; y <= 7.0 + 1e-9; y += step_m) out.aisle.push_back(render({0.75, y, 1.2}, 0.5 * kPi));
  const double tour_step_m = 0.2;
  for (const double x : {0.75, -3.5}) {
    if (!with_tour) break;
    for (double y = -8.0; y <= 7.0 + 1e-9; y += tour_step_m) out.tour.push_back(render({x, y, 1.2}, 0.5 * kPi));
    for (double y = 7.0; y >= -8.0 - 1e-9; y -= tour_step_m) out.tour.push_back(render({x, y, 1.2}, -0.5 * kPi));
  }
  for (int k = 0; k < 16 && with_tour; ++k) out.tour.push_back(render({-1.0, -2.0, 1.2}, 2.0 * kPi * k / 16.0));
  out.ok = true;
  return out;
}

// The default scenario's camera (10 m), with the tour.
const Scene& scene() {
  static const Scene s = makeScene(10.0, true);
  return s;
}

// The same aisle seen by a 5 m sensor (the range docs/mapping.md sizes the grid for).
const Scene& shortRangeScene() {
  static const Scene s = makeScene(5.0, false);
  return s;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// One iteration maps the whole aisle (151 frames) with a fresh mapper; counters are per-frame
// medians and p90 of thread CPU time, total and per step.
void BM_MappingStepAisle(benchmark::State& state) {
  const Scene& s = state.range(0) == 10 ? scene() : shortRangeScene();
  if (!s.ok) {
    state.SkipWithError("AWS warehouse not found under the shared data dir");
    return;
  }
  std::vector<double> total;
  std::vector<double> points, slide, novelty, integrate, update, em, insert;
  double novel = 0;
  double added = 0;
  double mc = 0;
  for (auto _ : state) {
    SoloMap mapper(FrameMapper::Config{}, 1, 1, threadCpuSeconds);
    total.clear();
    points.clear(); slide.clear(); novelty.clear(); integrate.clear(); update.clear(); em.clear(); insert.clear();
    novel = added = mc = 0;
    for (const Frame& f : s.aisle) {
      const FrameResult r = mapper.process(s.view(f), f.body_W, kSeed);
      const FrameTimings& t = r.stats.timings;
      total.push_back(t.total_s);
      points.push_back(t.points_s); slide.push_back(t.slide_s); novelty.push_back(t.novelty_s);
      integrate.push_back(t.integrate_s); update.push_back(t.update_s); em.push_back(t.em_s);
      insert.push_back(t.insert_s);
      novel += static_cast<double>(r.stats.novel);
      added += static_cast<double>(r.stats.new_components);
      mc += static_cast<double>(r.stats.mc_samples);
      benchmark::DoNotOptimize(r.added.data());
    }
  }
  const double n = static_cast<double>(s.aisle.size());
  state.counters["frames"] = n;
  state.counters["median_ms"] = 1e3 * quantile(total, 0.5);
  state.counters["p90_ms"] = 1e3 * quantile(total, 0.9);
  state.counters["mean_ms"] = 1e3 * mean(total);
  state.counters["em_mean_ms"] = 1e3 * mean(em);
  state.counters["max_ms"] = 1e3 * quantile(total, 1.0);
  state.counters["points_ms"] = 1e3 * quantile(points, 0.5);
  state.counters["slide_mc_ms"] = 1e3 * quantile(slide, 0.5);
  state.counters["novelty_ms"] = 1e3 * quantile(novelty, 0.5);
  state.counters["integrate_ms"] = 1e3 * quantile(integrate, 0.5);
  state.counters["update_ms"] = 1e3 * quantile(update, 0.5);
  state.counters["em_ms"] = 1e3 * quantile(em, 0.5);
  state.counters["insert_ms"] = 1e3 * quantile(insert, 0.5);
  state.counters["novel_per_frame"] = novel / n;
  state.counters["new_per_frame"] = added / n;
  state.counters["mc_samples_per_frame"] = mc / n;
}
BENCHMARK(BM_MappingStepAisle)->ArgName("range_m")->Arg(10)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);

// Map size after the tour: GMM (binary file of gmm_codec, and 28 B per component on the wire)
// versus an OctoMap of the same frames at 0.1 m (memoryUsage and writeBinary).
void BM_MapSizeTour(benchmark::State& state) {
  const Scene& s = scene();
  if (!s.ok) {
    state.SkipWithError("AWS warehouse not found under the shared data dir");
    return;
  }
  for (auto _ : state) {
    SoloMap mapper(FrameMapper::Config{}, 1, 1, threadCpuSeconds);
    octomap::OcTree tree(kOctomapResolutionM);
    FrameTimings sum;
    double mc_samples = 0.0;
    double gmm_cpu_s = 0.0;
    double octomap_cpu_s = 0.0;
    for (const Frame& f : s.tour) {
      const double t0 = threadCpuSeconds();
      const FrameResult r = mapper.process(s.view(f), f.body_W, kSeed);
      const double t1 = threadCpuSeconds();
      sum.slide_s += r.stats.timings.slide_s;
      sum.novelty_s += r.stats.timings.novelty_s;
      sum.integrate_s += r.stats.timings.integrate_s;
      sum.update_s += r.stats.timings.update_s;
      sum.em_s += r.stats.timings.em_s;
      mc_samples += static_cast<double>(r.stats.mc_samples);
      const PointCloud& c = mapper.mapper().lastCloud();
      octomap::Pointcloud returns;
      octomap::Pointcloud no_returns;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const Eigen::Vector3f& p = c.points_W[i];
        (c.in_range[i] != 0 ? returns : no_returns).push_back(p.x(), p.y(), p.z());
      }
      const octomap::point3d o(c.origin_W.x(), c.origin_W.y(), c.origin_W.z());
      tree.insertPointCloud(returns, o);
      // No-return beams end exactly at max range along their ray: a max range just short of it
      // makes OctoMap clear them without marking an endpoint, as the GMM's grid does.
      tree.insertPointCloud(no_returns, o, s.camera.max_range_m - 0.01);
      octomap_cpu_s += threadCpuSeconds() - t1;
      gmm_cpu_s += t1 - t0;
    }
    const auto all = mapper.store().all();
    std::vector<GaussianComponent> components;
    components.reserve(all.size());
    for (const GmmStore::Entry* e : all) components.push_back(e->component);
    const double gmm_file_bytes = static_cast<double>(gmm_codec::encode(components).size());
    const double gmm_wire_bytes = 28.0 * static_cast<double>(components.size());
    std::stringstream octo;
    tree.writeBinary(octo);
    const double octo_binary_bytes = static_cast<double>(octo.str().size());
    std::stringstream octo_full;  // .ot: every node's log-odds, not only free/occupied bits
    tree.write(octo_full);
    state.counters["octomap_full_kB"] = static_cast<double>(octo_full.str().size()) / 1e3;
    const double octo_memory_bytes = static_cast<double>(tree.memoryUsage());
    state.counters["frames"] = static_cast<double>(s.tour.size());
    state.counters["components"] = static_cast<double>(components.size());
    state.counters["gmm_file_kB"] = gmm_file_bytes / 1e3;
    state.counters["gmm_wire_kB"] = gmm_wire_bytes / 1e3;
    state.counters["gmm_store_mem_kB"] = static_cast<double>(mapper.store().memoryBytes()) / 1e3;
    state.counters["octomap_nodes"] = static_cast<double>(tree.size());
    state.counters["octomap_binary_kB"] = octo_binary_bytes / 1e3;
    state.counters["octomap_memory_kB"] = octo_memory_bytes / 1e3;
    state.counters["ratio_octobin_gmmfile"] = octo_binary_bytes / gmm_file_bytes;
    state.counters["ratio_octobin_gmmwire"] = octo_binary_bytes / gmm_wire_bytes;
    state.counters["ratio_octomem_gmmfile"] = octo_memory_bytes / gmm_file_bytes;
    state.counters["gmm_ms_per_frame"] = 1e3 * gmm_cpu_s / static_cast<double>(s.tour.size());
    const double frames = static_cast<double>(s.tour.size());
    state.counters["gmm_slide_mc_ms_mean"] = 1e3 * sum.slide_s / frames;
    state.counters["gmm_novelty_ms_mean"] = 1e3 * sum.novelty_s / frames;
    state.counters["gmm_integrate_ms_mean"] = 1e3 * sum.integrate_s / frames;
    state.counters["gmm_update_ms_mean"] = 1e3 * sum.update_s / frames;
    state.counters["gmm_em_ms_mean"] = 1e3 * sum.em_s / frames;
    state.counters["mc_samples_per_frame"] = mc_samples / frames;
    state.counters["octomap_ms_per_frame"] = 1e3 * octomap_cpu_s / static_cast<double>(s.tour.size());
  }
}
BENCHMARK(BM_MapSizeTour)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace murmur::mapping

BENCHMARK_MAIN();

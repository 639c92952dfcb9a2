// Evaluation grid ingest rate (frames/s) in the AWS small warehouse at 160x120 for pixel strides
// 1, 2, 4, 8, with the OcTree built from the dense mirror when read (default) and updated per frame
// (live_tree, the session-4 path), the cost of that build, and the cost of the entropy query
// (running sum) against a full leaf scan.
// Target (issue 7): 3 robots at 10 Hz within 25 % of one core, i.e. <= 8.3 ms per frame.
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include "monitor/evaluation/evaluation_grid.h"
#include "tests/support/shared_data.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/world_config.h"

namespace {

using murmur::monitor::EvaluationGrid;
using murmur::render::CameraModel;

const std::string kAwsWorld = murmur::testing::sharedDataDir() + "/worlds/aws_small_warehouse/worlds/small_warehouse.world";

struct Frames {
  Eigen::AlignedBox3d bounds_W;
  CameraModel camera = CameraModel::fromFov(160, 120, 90.0 * M_PI / 180.0, 10.0);
  std::vector<Eigen::Isometry3d> poses_W_C;
  std::vector<std::vector<std::uint16_t>> depth_mm;

  murmur::sensor::DepthImage view(std::size_t i) const { return {camera, depth_mm[i], poses_W_C[i]}; }
};

/// One robot's flight through the warehouse at 1 m/s, 10 Hz (0.1 m per frame), looking where it
/// goes with a +-30 deg yaw sweep: consecutive frames overlap as they do in a run.
Frames* awsFrames() {
  static std::unique_ptr<Frames> frames = []() -> std::unique_ptr<Frames> {
    if (!std::filesystem::exists(kAwsWorld)) return nullptr;
    auto f = std::make_unique<Frames>();
    const murmur::scene::World world = murmur::scene::loadWorld(murmur::scene::worldConfigFromPath(kAwsWorld));
    f->bounds_W = world.bounds_W;
    const std::vector<Eigen::Vector3d> waypoints{{0, -8, 1.2}, {0, 0, 1.5}, {-3, 5, 1.0}, {3, -5, 2.0},
                                                 {1, 8, 1.5},  {-2, -2, 3.0}, {2.5, 2, 1.0}, {0, -4, 1.8}};
    for (std::size_t w = 0; w + 1 < waypoints.size(); ++w) {
      const Eigen::Vector3d d = waypoints[w + 1] - waypoints[w];
      const int steps = static_cast<int>(d.norm() / 0.1);
      const double heading = std::atan2(d.y(), d.x());
      for (int s = 0; s < steps; ++s) {
        const Eigen::Vector3d p = waypoints[w] + d * (static_cast<double>(s) / steps);
        const double yaw = heading + 0.5 * std::sin(0.1 * static_cast<double>(f->poses_W_C.size()));
        f->poses_W_C.push_back(murmur::render::bodyPose(p, yaw) * f->camera.T_B_C);
      }
    }
    const murmur::render::DepthRenderer renderer(world.mesh, murmur::render::DepthRenderer::Config{});
    for (const Eigen::Isometry3d& T_W_C : f->poses_W_C) {
      f->depth_mm.emplace_back(f->camera.pixelCount());
      renderer.render(f->camera, T_W_C, f->depth_mm.back());
    }
    return f;
  }();
  return frames.get();
}

/// One iteration = one frame integrated, in flight order from an empty grid: the first frames see
/// only new space (the expensive case), later ones overlap what was seen before, as in a run.
/// Should the iterations outrun the flight, the grid restarts (untimed).
void ingest(benchmark::State& state, int stride, bool live_tree) {
  const Frames* frames = awsFrames();
  if (frames == nullptr) {
    state.SkipWithError("AWS warehouse data not found");
    return;
  }
  EvaluationGrid::Config config;
  config.pixel_stride = stride;
  config.live_tree = live_tree;
  auto grid = std::make_unique<EvaluationGrid>(frames->bounds_W, config);
  std::size_t i = 0;
  std::size_t cells = 0;
  for (auto _ : state) {
    if (i == frames->poses_W_C.size()) {
      state.PauseTiming();
      grid = std::make_unique<EvaluationGrid>(frames->bounds_W, config);
      i = 0;
      state.ResumeTiming();
    }
    cells += grid->integrate(frames->view(i++)).updated_cells;
    benchmark::DoNotOptimize(grid->entropyBits());
  }
  state.counters["frames_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["cells_per_frame"] =
      benchmark::Counter(static_cast<double>(cells) / static_cast<double>(state.iterations()));
}

/// Baseline: plain OctoMap insertPointCloud of the same frames' hit points (its own per-frame key
/// sets and ray casting; no box clipping, no-returns dropped, so it does less than ingest()).
void octomapBaseline(benchmark::State& state, int stride) {
  const Frames* frames = awsFrames();
  if (frames == nullptr) {
    state.SkipWithError("AWS warehouse data not found");
    return;
  }
  const EvaluationGrid::Config config;
  auto make = [&] {
    auto tree = std::make_unique<octomap::OcTree>(config.resolution_m);
    tree->setProbHit(config.prob_hit);
    tree->setProbMiss(config.prob_miss);
    tree->setClampingThresMin(config.clamp_min);
    tree->setClampingThresMax(config.clamp_max);
    return tree;
  };
  auto tree = make();
  const CameraModel& cam = frames->camera;
  std::size_t i = 0;
  octomap::Pointcloud cloud;
  for (auto _ : state) {
    if (i == frames->poses_W_C.size()) {
      state.PauseTiming();
      tree = make();
      i = 0;
      state.ResumeTiming();
    }
    const Eigen::Isometry3d& T_W_C = frames->poses_W_C[i];
    const std::vector<std::uint16_t>& depth = frames->depth_mm[i++];
    cloud.clear();
    for (int v = 0; v < cam.height; v += stride) {
      for (int u = 0; u < cam.width; u += stride) {
        const std::uint16_t d = depth[static_cast<std::size_t>(v * cam.width + u)];
        if (d == 0) continue;
        const Eigen::Vector3d p_W = T_W_C * (1e-3 * d * cam.ray_C(u, v));
        cloud.push_back(static_cast<float>(p_W.x()), static_cast<float>(p_W.y()), static_cast<float>(p_W.z()));
      }
    }
    const Eigen::Vector3d o = T_W_C.translation();
    tree->insertPointCloud(cloud, octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                                   static_cast<float>(o.z())));
  }
  state.counters["frames_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

/// The tree built from the mirror after the whole flight (what the monitor pays once, at the end,
/// for evaluation_grid.bt); the flight itself is not timed.
void treeBuild(benchmark::State& state, int stride) {
  const Frames* frames = awsFrames();
  if (frames == nullptr) {
    state.SkipWithError("AWS warehouse data not found");
    return;
  }
  EvaluationGrid::Config config;
  config.pixel_stride = stride;
  for (auto _ : state) {
    state.PauseTiming();
    auto grid = std::make_unique<EvaluationGrid>(frames->bounds_W, config);
    for (std::size_t i = 0; i < frames->poses_W_C.size(); ++i) grid->integrate(frames->view(i));
    state.ResumeTiming();
    benchmark::DoNotOptimize(grid->tree().getNumLeafNodes());
    state.PauseTiming();
    grid.reset();
    state.ResumeTiming();
  }
}

/// Entropy query after a full pass: the O(1) running sum and the O(leaves) scan it replaces.
void entropyQuery(benchmark::State& state, bool scan) {
  const Frames* frames = awsFrames();
  if (frames == nullptr) {
    state.SkipWithError("AWS warehouse data not found");
    return;
  }
  EvaluationGrid::Config config;
  config.pixel_stride = 4;
  static std::unique_ptr<EvaluationGrid> grid;
  if (!grid) {
    grid = std::make_unique<EvaluationGrid>(frames->bounds_W, config);
    for (std::size_t i = 0; i < frames->poses_W_C.size(); ++i) grid->integrate(frames->view(i));
  }
  for (auto _ : state) benchmark::DoNotOptimize(scan ? grid->entropyBitsByLeafScan() : grid->entropyBits());
  state.counters["leaves"] = static_cast<double>(grid->tree().getNumLeafNodes());
  state.counters["box_cells"] = static_cast<double>(grid->cellCount());
}

}  // namespace

int main(int argc, char** argv) {
  // One repetition = one whole flight, so each figure is the mean over every frame of it.
  const Frames* frames = awsFrames();
  const auto flight = static_cast<benchmark::IterationCount>(frames != nullptr ? frames->poses_W_C.size() : 1);
  for (const int stride : {1, 2, 4, 8}) {
    for (const bool live : {false, true}) {
      if (live && stride != 2 && stride != 4) continue;
      benchmark::RegisterBenchmark(
          ("Ingest/aws/160x120/stride:" + std::to_string(stride) + (live ? "/live_tree" : "")).c_str(), ingest, stride, live)
          ->Iterations(flight)
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::RegisterBenchmark("TreeBuildAtEnd/aws/160x120/stride:2", treeBuild, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
  for (const int stride : {2, 4}) {
    benchmark::RegisterBenchmark(("OctomapInsertPointCloud/aws/160x120/stride:" + std::to_string(stride)).c_str(),
                                 octomapBaseline, stride)
        ->Iterations(flight)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("EntropyQuery/running_sum", entropyQuery, false)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("EntropyQuery/leaf_scan", entropyQuery, true)->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

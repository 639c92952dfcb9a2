// Can the monitor keep up with a team? 16 (or 3) robots' depth frames at 10 Hz simulated, 160x120,
// fed through the monitor's evaluation path (FrameBacklog -> EvaluationGrid -> ExplorationMetrics)
// in the AWS small warehouse. One iteration = 20 simulated seconds from an empty grid.
//  * "unbounded": every frame queued is evaluated at once; cpu_share = CPU seconds / simulated
//    seconds, i.e. the share of one core the monitor needs at a real-time factor of 1.
//  * "budget 25%": per 0.1 s tick the backlog is evaluated for at most 25 ms of CPU (what the
//    monitor may spend at real time); frames_left is the backlog at the end (0 = keeps up).
// Frames are rendered beforehand (not timed); robot k flies the same path as bench_monitor_evaluation,
// offset by k * 38 frames, so the robots see different parts of the building at the same time.
#include <time.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "monitor/app/frame_backlog.h"
#include "tests/support/shared_data.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/world_config.h"

namespace {

using murmur::monitor::EvaluationGrid;
using murmur::monitor::ExplorationMetrics;
using murmur::monitor::FrameBacklog;

constexpr double kTickS = 0.1;            // 10 Hz
constexpr int kTicks = 200;               // 20 simulated seconds
constexpr double kBudgetShare = 0.25;     // of one core (issue 7)
constexpr int kOffsetFrames = 38;

const std::string kAwsWorld = murmur::testing::sharedDataDir() + "/worlds/aws_small_warehouse/worlds/small_warehouse.world";

double cpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Flight {
  Eigen::AlignedBox3d bounds_W;
  murmur::render::CameraModel camera = murmur::render::CameraModel::fromFov(160, 120, 90.0 * M_PI / 180.0, 10.0);
  std::vector<Eigen::Isometry3d> poses_W_C;
  std::vector<std::vector<std::uint16_t>> depth_mm;

  murmur::dds::SensorFrame frame(int robot, int tick) const {
    const std::size_t i = static_cast<std::size_t>(tick + robot * kOffsetFrames) % poses_W_C.size();
    murmur::dds::SensorFrame f;
    f.robot = static_cast<std::uint16_t>(robot);
    f.tick = static_cast<std::uint32_t>(tick);
    f.stamp_ns = static_cast<std::uint64_t>(std::llround(tick * kTickS * 1e9));
    f.T_W_C = poses_W_C[i];
    // As received: the intrinsics travel in single precision.
    f.camera = murmur::sensor::PinholeCamera{camera.width,
                                             camera.height,
                                             static_cast<float>(camera.fx),
                                             static_cast<float>(camera.fy),
                                             static_cast<float>(camera.cx),
                                             static_cast<float>(camera.cy),
                                             static_cast<float>(camera.max_range_m)};
    f.depth_mm = depth_mm[i];
    return f;
  }
};

const Flight* flight() {
  static std::unique_ptr<Flight> f = []() -> std::unique_ptr<Flight> {
    if (!std::filesystem::exists(kAwsWorld)) return nullptr;
    auto out = std::make_unique<Flight>();
    const murmur::scene::World world = murmur::scene::loadWorld(murmur::scene::worldConfigFromPath(kAwsWorld));
    out->bounds_W = world.bounds_W;
    const std::vector<Eigen::Vector3d> waypoints{{0, -8, 1.2}, {0, 0, 1.5}, {-3, 5, 1.0}, {3, -5, 2.0},
                                                 {1, 8, 1.5},  {-2, -2, 3.0}, {2.5, 2, 1.0}, {0, -4, 1.8}};
    for (std::size_t w = 0; w + 1 < waypoints.size(); ++w) {
      const Eigen::Vector3d d = waypoints[w + 1] - waypoints[w];
      const int steps = static_cast<int>(d.norm() / 0.1);
      const double heading = std::atan2(d.y(), d.x());
      for (int s = 0; s < steps; ++s) {
        const Eigen::Vector3d p = waypoints[w] + d * (static_cast<double>(s) / steps);
        const double yaw = heading + 0.5 * std::sin(0.1 * static_cast<double>(out->poses_W_C.size()));
        out->poses_W_C.push_back(murmur::render::bodyPose(p, yaw) * out->camera.T_B_C);
      }
    }
    const murmur::render::DepthRenderer renderer(world.mesh, murmur::render::DepthRenderer::Config{});
    for (const Eigen::Isometry3d& T_W_C : out->poses_W_C) {
      out->depth_mm.emplace_back(out->camera.pixelCount());
      renderer.render(out->camera, T_W_C, out->depth_mm.back());
    }
    return out;
  }();
  return f.get();
}

/// args: robots, pixel stride, frame stride, budgeted (0/1).
void BM_TeamEvaluation(benchmark::State& state) {
  const Flight* f = flight();
  if (f == nullptr) {
    state.SkipWithError("AWS warehouse data not found");
    return;
  }
  const int robots = static_cast<int>(state.range(0));
  EvaluationGrid::Config grid_config;
  grid_config.pixel_stride = static_cast<int>(state.range(1));
  FrameBacklog::Config backlog_config;
  backlog_config.capacity = 256 * static_cast<std::size_t>(robots);  // monitor.frame_queue_depth per robot
  backlog_config.frame_stride = static_cast<int>(state.range(2));
  const bool budgeted = state.range(3) != 0;
  double cpu_s = 0.0, evaluated = 0.0, dropped = 0.0, skipped = 0.0, left = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    EvaluationGrid grid(f->bounds_W, grid_config);
    ExplorationMetrics metrics;
    FrameBacklog backlog(grid, metrics, backlog_config);
    state.ResumeTiming();
    const double start = cpuSeconds();
    for (int tick = 0; tick < kTicks; ++tick) {
      for (int r = 1; r <= robots; ++r) backlog.push(f->frame(r, tick));
      const double until = cpuSeconds() + kBudgetShare * kTickS;
      backlog.evaluate([&] { return !budgeted || cpuSeconds() < until; });
    }
    cpu_s += cpuSeconds() - start;
    evaluated += static_cast<double>(backlog.evaluated());
    dropped += static_cast<double>(backlog.dropped());
    skipped += static_cast<double>(backlog.skipped());
    left += static_cast<double>(backlog.pending());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["cpu_share"] = cpu_s / n / (kTicks * kTickS);  // of one core, per simulated second
  state.counters["frames_in"] = static_cast<double>(robots * kTicks);
  state.counters["evaluated"] = evaluated / n;
  state.counters["dropped"] = dropped / n;
  state.counters["skipped"] = skipped / n;
  state.counters["frames_left"] = left / n;
}
// 3 robots at the defaults (pixel stride 2, every frame), then 16 robots at reduced rates.
BENCHMARK(BM_TeamEvaluation)
    ->ArgNames({"robots", "pixel_stride", "frame_stride", "budgeted"})
    ->Args({3, 2, 1, 0})
    ->Args({16, 2, 1, 0})
    ->Args({16, 4, 2, 0})
    ->Args({16, 8, 2, 0})
    ->Args({16, 4, 2, 1})
    ->Args({16, 8, 2, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

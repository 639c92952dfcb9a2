// Depth rendering throughput (rays/s) in the AWS warehouse and a 100 x 60 x 12 m procedural
// warehouse: packets (rtcIntersect8 / 16) on 1 and 2 threads against single rays (rtcIntersect1).
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <benchmark/benchmark.h>

#include "tests/support/shared_data.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/procedural_warehouse.h"
#include "world_sim/scene/world_config.h"

namespace {

using murmur::render::CameraModel;
using murmur::render::DepthRenderer;

const std::string kAwsWorld = murmur::testing::sharedDataDir() + "/worlds/aws_small_warehouse/worlds/small_warehouse.world";

struct Scene {
  murmur::scene::World world;
  std::vector<Eigen::Isometry3d> poses_W_C;  // cycled through, one per frame
  std::map<std::tuple<int, int, bool>, std::unique_ptr<DepthRenderer>> renderers;  // (threads, packet, robust)

  const DepthRenderer& renderer(int threads, int packet, bool robust) {
    auto& slot = renderers[{threads, packet, robust}];
    if (!slot) {
      DepthRenderer::Config c;
      c.threads = threads;
      c.packet_size = packet == 1 ? 16 : packet;
      c.robust = robust;
      slot = std::make_unique<DepthRenderer>(world.mesh, c);
    }
    return *slot;
  }
};

Eigen::Isometry3d pose(double x, double y, double z, double yaw_deg) {
  return murmur::render::bodyPose({x, y, z}, yaw_deg * M_PI / 180.0) *
         murmur::render::forwardCameraMount(Eigen::Vector3d(0.1, 0, 0), 0.0);
}

Scene* awsScene() {
  static std::unique_ptr<Scene> scene = [] {
    if (!std::filesystem::exists(kAwsWorld)) return std::unique_ptr<Scene>();
    auto s = std::make_unique<Scene>();
    s->world = murmur::scene::loadWorld(murmur::scene::worldConfigFromPath(kAwsWorld));
    s->poses_W_C = {pose(0, -8, 1.2, 90),  pose(0, 0, 1.5, 0),     pose(-3, 5, 1.0, -90), pose(3, -5, 2.0, 180),
                    pose(1, 8, 1.5, -120), pose(-2, -2, 3.0, 45),  pose(2.5, 2, 1.0, 135), pose(0, -4, 1.8, 270)};
    return s;
  }();
  return scene.get();
}

Scene* proceduralScene() {
  static std::unique_ptr<Scene> scene = [] {
    auto s = std::make_unique<Scene>();
    murmur::scene::ProceduralWarehouse::Config c;
    c.size_m = {100.0, 60.0, 12.0};
    c.roof = true;
    const murmur::scene::ProceduralWarehouse generator(c);
    s->world = generator.generate();
    int k = 0;
    for (const auto& aisle : generator.aisles()) {
      const double x = aisle.start_W.x() + (aisle.end_W.x() - aisle.start_W.x()) * (0.2 + 0.1 * (k % 6));
      s->poses_W_C.push_back(pose(x, aisle.start_W.y(), 1.5, (k % 4) * 90.0 + 10.0));
      ++k;
    }
    return s;
  }();
  return scene.get();
}

void renderFrames(benchmark::State& state, Scene* (*get)(), int width, int height, int threads, int packet,
                  bool robust) {
  Scene* scene = get();
  if (scene == nullptr) {
    state.SkipWithError("AWS warehouse data not found");
    return;
  }
  const CameraModel camera = CameraModel::fromFov(width, height, 90.0 * M_PI / 180.0, 20.0);
  std::vector<std::uint16_t> depth(camera.pixelCount());
  const DepthRenderer& renderer = scene->renderer(threads, packet, robust);
  std::size_t frame = 0;
  const std::clock_t cpu_start = std::clock();  // process CPU time: all render threads
  for (auto _ : state) {
    const Eigen::Isometry3d& T_W_C = scene->poses_W_C[frame++ % scene->poses_W_C.size()];
    if (packet == 1) {
      renderer.renderSingleRay(camera, T_W_C, depth);
    } else {
      renderer.render(camera, T_W_C, depth);
    }
    benchmark::DoNotOptimize(depth.data());
  }
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double rays = static_cast<double>(camera.pixelCount()) * static_cast<double>(state.iterations());
  // Wall-clock rate, and the rate per CPU-second (= per core): the machine is shared, so the
  // second is the one to compare with the 30 M rays/s per core target.
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(camera.pixelCount()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rays_per_cpu_s"] = benchmark::Counter(cpu_s > 0.0 ? rays / cpu_s : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  struct World {
    const char* name;
    Scene* (*get)();
  };
  for (const World& w : {World{"aws", awsScene}, World{"procedural100x60x12", proceduralScene}}) {
    for (auto [width, height] : {std::pair{160, 120}, std::pair{320, 240}}) {
      const std::string base = std::string("Render/") + w.name + "/" + std::to_string(width) + "x" + std::to_string(height);
      benchmark::RegisterBenchmark((base + "/single_ray/threads:1").c_str(), renderFrames, w.get, width, height, 1, 1, false)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
      for (int packet : {8, 16}) {
        for (int threads : {1, 2}) {
          benchmark::RegisterBenchmark(
              (base + "/packet" + std::to_string(packet) + "/threads:" + std::to_string(threads)).c_str(), renderFrames,
              w.get, width, height, threads, packet, false)
              ->UseRealTime()
              ->Unit(benchmark::kMillisecond);
        }
      }
      benchmark::RegisterBenchmark((base + "/packet16_robust/threads:1").c_str(), renderFrames, w.get, width, height,
                                   1, 16, true)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

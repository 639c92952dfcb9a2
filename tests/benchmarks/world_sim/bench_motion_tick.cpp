// Pure simulator work per tick for N robots: evaluate each trajectory and sweep its sphere
// against the 100 x 60 x 12 m procedural warehouse (no DDS, no rendering).
#include <vector>

#include <benchmark/benchmark.h>

#include "world_sim/motion/robot_body.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/scene/procedural_warehouse.h"

namespace {

using murmur::motion::CollisionChecker;
using murmur::motion::RobotBody;

void motionTick(benchmark::State& state) {
  static const murmur::scene::ProceduralWarehouse generator([] {
    murmur::scene::ProceduralWarehouse::Config c;
    c.size_m = {100.0, 60.0, 12.0};
    return c;
  }());
  static const murmur::scene::World world = generator.generate();
  static const CollisionChecker checker(world.mesh, CollisionChecker::Config{});
  const int robots = static_cast<int>(state.range(0));
  constexpr double kTickS = 0.1, kSpeedMps = 2.0;
  std::vector<RobotBody> bodies;
  // Each robot flies up and down an aisle at 2 m/s; a new trajectory every 40 ticks.
  const auto aisles = generator.aisles();
  const auto command = [&](int i, double t0) {
    const auto& a = aisles[static_cast<std::size_t>(i) % aisles.size()];
    const Eigen::Vector3d from = bodies[static_cast<std::size_t>(i)].state().position_W;
    const Eigen::Vector3d to = (from - a.start_W).norm() < (from - a.end_W).norm() ? a.end_W : a.start_W;
    const Eigen::Vector3d goal(to.x(), to.y(), from.z());
    murmur::motion::PolySegment seg;
    seg.duration_s = std::max(1.0, (goal - from).norm() / kSpeedMps);
    for (int k = 0; k < 3; ++k) {
      seg.coeffs[static_cast<std::size_t>(k)] = murmur::motion::quinticBoundary(from[k], 0, 0, goal[k], 0, 0, seg.duration_s);
    }
    bodies[static_cast<std::size_t>(i)].setTrajectory(murmur::motion::PolyTrajectory(t0, {seg}));
  };
  for (int i = 0; i < robots; ++i) {
    const auto& a = aisles[static_cast<std::size_t>(i) % aisles.size()];
    bodies.emplace_back(checker, a.start_W + Eigen::Vector3d(0.5 * i, 0.0, 1.0 + 0.1 * i), 0.0);
    command(i, 0.0);
  }
  int tick = 0;
  for (auto _ : state) {
    ++tick;
    for (int i = 0; i < robots; ++i) {
      if (tick % 40 == 0) command(i, tick * kTickS);
      benchmark::DoNotOptimize(bodies[static_cast<std::size_t>(i)].step(tick * kTickS));
    }
  }
  int collisions = 0;
  for (const RobotBody& b : bodies) collisions += b.state().collisions;
  state.counters["collisions"] = collisions;  // must stay 0: the robots fly along free aisles
  state.counters["ticks_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(motionTick)->Arg(3)->Arg(16)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

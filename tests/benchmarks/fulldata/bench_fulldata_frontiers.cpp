// E4's frontiers of the team's global grid, per replan: the full pass over every allocated block
// (GlobalFrontiers) against the incremental tracker (FrontierTracker), on grids of 800 and
// 8,000 blocks, after one frame's beams. See docs/benchmarks/fulldata.md.
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "robot_agent/fulldata/frontier_tracker.h"
#include "robot_agent/fulldata/global_frontiers.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"

namespace murmur::fulldata {
namespace {

constexpr float kBlockM = 1.6F;  // 16 cells of 0.1 m

// A frame of 400 beams from `origin`, 80 % returns, ends within 3 m (a depth frame's reach).
mapping::BeamBatch frame(std::mt19937& rng, const Eigen::Vector3f& origin, std::vector<Eigen::Vector3f>& ends,
                         std::vector<std::uint8_t>& in_range) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::bernoulli_distribution returns(0.8);
  ends.clear();
  in_range.clear();
  for (int i = 0; i < 400; ++i) {
    ends.push_back(origin + Eigen::Vector3f(3.0F * u(rng), 3.0F * u(rng), 1.2F * u(rng)));
    in_range.push_back(returns(rng) ? 1 : 0);
  }
  return mapping::BeamBatch{origin, ends, in_range};
}

// A global grid of about `blocks` allocated blocks: frames along a lawnmower over a floor
// two blocks high, whose width grows with the block count.
GlobalOccupancyGrid makeGrid(int blocks, std::mt19937& rng) {
  GlobalOccupancyGrid grid(mapping::OccupancyGrid::Config{}, GlobalOccupancyGrid::Config{});
  std::vector<Eigen::Vector3f> ends;
  std::vector<std::uint8_t> in_range;
  const float side_m = std::sqrt(static_cast<float>(blocks) / 2.0F) * kBlockM;  // two blocks high
  for (float y = 0.0F; y < side_m && static_cast<int>(grid.blockCount()) < blocks; y += 2.0F)
    for (float x = 0.0F; x < side_m && static_cast<int>(grid.blockCount()) < blocks; x += 1.5F)
      grid.integrate(frame(rng, Eigen::Vector3f(x, y, 1.6F), ends, in_range));
  return grid;
}

GlobalFrontiers rules() {
  GlobalFrontiers::Config c;  // the whole grid
  return GlobalFrontiers(mapping::OccupancyGrid::Config{}, c);
}

// The full pass after one more frame (the frame itself is not timed).
void BM_FrontiersFullPass(benchmark::State& state) {
  std::mt19937 rng(3);
  GlobalOccupancyGrid grid = makeGrid(static_cast<int>(state.range(0)), rng);
  const GlobalFrontiers full = rules();
  std::vector<Eigen::Vector3f> ends;
  std::vector<std::uint8_t> in_range;
  std::size_t clusters = 0;
  for (auto _ : state) {
    state.PauseTiming();
    grid.integrate(frame(rng, Eigen::Vector3f(4.0F, 4.0F, 1.6F), ends, in_range));
    state.ResumeTiming();
    clusters = full.clusters(grid).size();
    benchmark::DoNotOptimize(clusters);
  }
  state.counters["blocks"] = static_cast<double>(grid.blockCount());
  state.counters["clusters"] = static_cast<double>(clusters);
}
BENCHMARK(BM_FrontiersFullPass)->Arg(800)->Arg(8000)->Unit(benchmark::kMillisecond);

// The tracker after the same frame: its update (the rescans of the frame's blocks and their
// neighbours) and, with the second argument 1, the query that bins the cached frontier cells.
void BM_FrontiersTracker(benchmark::State& state) {
  std::mt19937 rng(3);
  GlobalOccupancyGrid grid = makeGrid(static_cast<int>(state.range(0)), rng);
  const bool query = state.range(1) != 0;
  FrontierTracker tracker(rules());
  tracker.update(grid);
  std::vector<Eigen::Vector3f> ends;
  std::vector<std::uint8_t> in_range;
  std::size_t clusters = 0;
  double rescanned = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    grid.integrate(frame(rng, Eigen::Vector3f(4.0F, 4.0F, 1.6F), ends, in_range));
    state.ResumeTiming();
    rescanned += static_cast<double>(tracker.update(grid).blocks_rescanned);
    if (query) clusters = tracker.clusters().size();
    benchmark::DoNotOptimize(clusters);
  }
  state.counters["blocks"] = static_cast<double>(grid.blockCount());
  state.counters["rescanned"] = rescanned / static_cast<double>(state.iterations());
  if (query) {
    state.counters["clusters"] = static_cast<double>(clusters);
    state.counters["frontier_cells"] = static_cast<double>(tracker.cells().size());
  }
}
BENCHMARK(BM_FrontiersTracker)->ArgsProduct({{800, 8000}, {1, 0}})->ArgNames({"blocks", "query"})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace murmur::fulldata

BENCHMARK_MAIN();

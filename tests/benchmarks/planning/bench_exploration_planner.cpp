// One full replan of ExplorationPlanner (safe set, Algorithm 1, distance field, MCTS) on the
// default 160 x 160 x 64 local grid, and its parts: the snapshot adapter and the view library.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/grid_snapshot_builder.h"

namespace murmur::planning {
namespace {

constexpr float kFree = 0.1192F;     // the default mapping grid's lower clamp
constexpr float kOccupied = 0.9707F;  // its upper clamp
const Eigen::Vector3d kStart_W(8.0, 8.0, 1.5);

// 16 m x 16 m x 6.4 m at 0.1 m (the default mapping box): explored free within 5 m of the
// centre (x, y), unknown beyond, 30 occupied 0.8 m boxes in the free part, occupied floor and
// ceiling below 0.3 m and above 4.5 m; a robot-sized hole is left clear around the start.
const GridSnapshot& localGrid() {
  static const GridSnapshot grid = [] {
    GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {160, 160, 64}, 0.5F);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Eigen::Vector3d> boxes;
    for (int b = 0; b < 30; ++b) boxes.emplace_back(3.0 + 10.0 * u(rng), 3.0 + 10.0 * u(rng), 0.5 + 3.5 * u(rng));
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const Eigen::Vector3d c = g.cellCenter_W(g.unlinear(i));
      float p = std::hypot(c.x() - kStart_W.x(), c.y() - kStart_W.y()) < 5.0 ? kFree : 0.5F;
      for (const Eigen::Vector3d& b : boxes)
        if ((c - b).cwiseAbs().maxCoeff() < 0.4 && (c - kStart_W).norm() > 1.5) p = kOccupied;
      if (c.z() < 0.3 || c.z() > 4.5) p = kOccupied;
      g.occupancy[static_cast<std::size_t>(i)] = p;
    }
    return g;
  }();
  return grid;
}

// A library in steady state: one earlier Algorithm 1 pass on the same grid, plus 200
// teammates' views outside the grid.
ViewLibrary warmLibrary(const ExplorationPlanner::Config& config) {
  ViewLibrary library(config.view_library, 1, 0);
  SafeSet safe(config.safe_set);
  safe.update(localGrid());
  InformationReward information(config.information);
  std::mt19937_64 rng(5);
  library.update(localGrid(), safe, information, 1, rng);
  ViewLibraryDelta remote;
  remote.robot = 2;
  remote.stamp_ns = 1;
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (std::uint32_t i = 0; i < 200; ++i) {
    Eigen::Vector3d p(8.0 + u(rng), 8.0 + u(rng), 1.5);
    if ((p - kStart_W).cwiseAbs().maxCoeff() < 9.0) p.x() += 20.0;
    remote.upsert.push_back({ViewId::make(2, 0, i + 1), {p, 0.0}, 20.0});
  }
  library.merge(remote);
  return library;
}

double p90(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(s.size()))) - 1];
}

void fullReplan(benchmark::State& state, DistanceSource source) {
  ExplorationPlanner::Config config;
  config.distance_source = source;
  ExplorationPlanner planner(config);
  const ViewLibrary warm = warmLibrary(config);
  const motion::FlatState start = restState(kStart_W, 0.3);
  static std::uint64_t seed = 0;  // a new seed every repetition: a spread of replans
  std::int64_t iterations = 0, views = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ViewLibrary library = warm;
    state.ResumeTiming();
    const PlanResult r = planner.plan(localGrid(), library, {.start = start, .now_s = 10.0, .seed = ++seed});
    benchmark::DoNotOptimize(r.reward);
    iterations = r.iterations;
    views = static_cast<std::int64_t>(library.size());
  }
  state.counters["mcts_iterations"] = static_cast<double>(iterations);
  state.counters["library_views"] = static_cast<double>(views);
}
void BM_FullReplanViewLibrary(benchmark::State& state) { fullReplan(state, DistanceSource::kViewLibrary); }
void BM_FullReplanFrontiers(benchmark::State& state) { fullReplan(state, DistanceSource::kFrontiers); }
void BM_FullReplanNoDistance(benchmark::State& state) { fullReplan(state, DistanceSource::kNone); }
BENCHMARK(BM_FullReplanViewLibrary)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(20)
    ->ComputeStatistics("p90", p90);
BENCHMARK(BM_FullReplanFrontiers)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(10)
    ->ComputeStatistics("p90", p90);
BENCHMARK(BM_FullReplanNoDistance)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(10)
    ->ComputeStatistics("p90", p90);

void BM_ViewLibraryUpdate(benchmark::State& state) {
  const ExplorationPlanner::Config config;
  SafeSet safe(config.safe_set);
  safe.update(localGrid());
  InformationReward information(config.information);
  const ViewLibrary warm = warmLibrary(config);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ViewLibrary library = warm;
    std::mt19937_64 rng(++seed);
    state.ResumeTiming();
    benchmark::DoNotOptimize(library.update(localGrid(), safe, information, 10, rng).upsert.size());
  }
}
BENCHMARK(BM_ViewLibraryUpdate)->Unit(benchmark::kMillisecond);

// A 160 x 160 x 64 mapping grid with 20,000 beams integrated, moved to a non-zero ring offset.
const mapping::OccupancyGrid& mappingGrid() {
  static const mapping::OccupancyGrid grid = [] {
    mapping::OccupancyGrid g(mapping::OccupancyGrid::Config{}, Eigen::Vector3f(8.0F, 8.0F, 3.2F));
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-5.0F, 5.0F);
    for (int b = 0; b < 20000; ++b)
      g.integrateBeam({8.0F, 8.0F, 3.2F}, Eigen::Vector3f(8.0F + u(rng), 8.0F + u(rng), 3.2F + 0.5F * u(rng)), true);
    g.moveTo({9.37F, 7.21F, 3.55F});
    return g;
  }();
  return grid;
}

void BM_GridSnapshotBuilder(benchmark::State& state) {
  const mapping::OccupancyGrid& grid = mappingGrid();
  const GridSnapshotBuilder builder(grid.config());
  GridSnapshot snap;
  for (auto _ : state) {
    builder.fill(grid, snap);
    benchmark::DoNotOptimize(snap.occupancy.data());
  }
  state.SetItemsProcessed(state.iterations() * snap.size());
}
BENCHMARK(BM_GridSnapshotBuilder)->Unit(benchmark::kMillisecond);

// Baseline: OccupancyGrid::probability() per cell (an exp each).
void BM_GridSnapshotPerCellProbability(benchmark::State& state) {
  const mapping::OccupancyGrid& grid = mappingGrid();
  const geometry::CellBox& box = grid.box();
  GridSnapshot snap = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, box.max - box.min, 0.5F);
  for (auto _ : state) {
    std::size_t i = 0;
    Eigen::Vector3i c;
    for (c.z() = box.min.z(); c.z() < box.max.z(); ++c.z())
      for (c.y() = box.min.y(); c.y() < box.max.y(); ++c.y())
        for (c.x() = box.min.x(); c.x() < box.max.x(); ++c.x()) snap.occupancy[i++] = grid.probability(c);
    benchmark::DoNotOptimize(snap.occupancy.data());
  }
  state.SetItemsProcessed(state.iterations() * snap.size());
}
BENCHMARK(BM_GridSnapshotPerCellProbability)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace murmur::planning

BENCHMARK_MAIN();

// Planning benchmarks: CSQMI per beam and per view, the distance transform and fast marching
// on the default 200 x 200 x 60 local grid, and MCTS iterations per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include "robot_agent/planning/beam_csqmi.h"
#include "robot_agent/planning/distance_field.h"
#include "robot_agent/planning/exploration_problem.h"
#include "robot_agent/planning/information_reward.h"
#include "robot_agent/planning/mcts.h"
#include "robot_agent/planning/safe_set.h"

namespace murmur::planning {
namespace {

// 20 m x 20 m x 6 m at 0.1 m: free (p 0.12) within 7 m of the centre in x/y, unknown beyond,
// with random occupied boxes (p 0.97) in the free part; z outside [0.3, 5.7] m occupied.
const GridSnapshot& syntheticGrid() {
  static const GridSnapshot grid = [] {
    GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {200, 200, 60}, 0.5F);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Eigen::Vector3d> boxes;
    for (int b = 0; b < 40; ++b) boxes.emplace_back(3.0 + 14.0 * u(rng), 3.0 + 14.0 * u(rng), 0.5 + 5.0 * u(rng));
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const Eigen::Vector3d c = g.cellCenter_W(g.unlinear(i));
      float p = 0.5F;
      if (std::hypot(c.x() - 10.0, c.y() - 10.0) < 7.0) p = 0.12F;
      for (const Eigen::Vector3d& b : boxes)
        if ((c - b).cwiseAbs().maxCoeff() < 0.4 && (c.head<2>() - Eigen::Vector2d(10, 10)).norm() > 1.5) p = 0.97F;
      if (c.z() < 0.3 || c.z() > 5.7) p = 0.97F;
      g.occupancy[static_cast<std::size_t>(i)] = p;
    }
    return g;
  }();
  return grid;
}

void beamInputs(std::vector<double>& mu, std::vector<double>& o, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  mu.clear();
  o.clear();
  for (int i = 0; i < 50; ++i) {
    mu.push_back(0.1 * (i + 1));
    o.push_back(u(rng) < 0.7 ? 0.12 : 0.2 + 0.7 * u(rng));
  }
}

void csqmiBeam(benchmark::State& state, double cutoff_sigmas, bool tabulated) {
  BeamCsqmi::Config c;
  c.kernel_cutoff_sigmas = cutoff_sigmas;
  c.tabulated_kernel = tabulated;
  BeamCsqmi csqmi(c);
  std::vector<std::vector<double>> mus(64), os(64);
  for (std::uint32_t i = 0; i < 64; ++i) beamInputs(mus[i], os[i], i);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(csqmi.evaluate(mus[k], os[k], 5.5));
    k = (k + 1) & 63U;
  }
  state.SetItemsProcessed(state.iterations());  // beams
}
// The default configuration (cutoff 4 sqrt(2) sigma, tabulated kernel), the same cutoff with
// std::exp (the baseline for the table), and the untruncated O(n^2) kernel.
void BM_CsqmiBeam50Cells(benchmark::State& state) { csqmiBeam(state, BeamCsqmi::Config{}.kernel_cutoff_sigmas, true); }
void BM_CsqmiBeam50CellsStdExp(benchmark::State& state) { csqmiBeam(state, BeamCsqmi::Config{}.kernel_cutoff_sigmas, false); }
void BM_CsqmiBeam50CellsFullKernel(benchmark::State& state) { csqmiBeam(state, 1e6, false); }
BENCHMARK(BM_CsqmiBeam50Cells);
BENCHMARK(BM_CsqmiBeam50CellsStdExp);
BENCHMARK(BM_CsqmiBeam50CellsFullKernel);

void BM_ViewReward(benchmark::State& state) {
  const GridSnapshot& g = syntheticGrid();
  InformationReward::Config ic;
  ic.camera.beam_stride_px = static_cast<int>(state.range(0));
  InformationReward info(ic);
  double yaw = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(info.view(g, {{10.0, 10.0, 2.0}, yaw}));
    yaw += 0.1;
  }
  state.SetItemsProcessed(state.iterations() * info.camera().beamCount());  // beams
  state.counters["beams"] = info.camera().beamCount();
}
BENCHMARK(BM_ViewReward)->Arg(32)->Arg(16);

void BM_SequenceReward3Views(benchmark::State& state) {
  const GridSnapshot& g = syntheticGrid();
  InformationReward info(InformationReward::Config{});
  double yaw = 0.0;
  for (auto _ : state) {
    const std::vector<ViewPose> views{{{10.0, 10.0, 2.0}, yaw}, {{10.5, 10.2, 2.0}, yaw + 0.5}, {{11.0, 10.6, 2.2}, yaw + 1.0}};
    benchmark::DoNotOptimize(info.sequence(g, views));
    yaw += 0.1;
  }
  state.SetItemsProcessed(state.iterations() * 3 * info.camera().beamCount());  // beams
}
BENCHMARK(BM_SequenceReward3Views);

void BM_SafeSetEdt200x200x60(benchmark::State& state) {
  const GridSnapshot& g = syntheticGrid();
  SafeSet safe(SafeSet::Config{});
  for (auto _ : state) {
    safe.update(g);
    benchmark::DoNotOptimize(safe.distances_m().data());
  }
  state.SetItemsProcessed(state.iterations() * g.size());  // cells
}
BENCHMARK(BM_SafeSetEdt200x200x60)->Unit(benchmark::kMillisecond);

std::vector<Eigen::Vector3d> someViews() {
  return {{10.0, 14.0, 2.0}, {6.0, 8.0, 1.5}, {25.0, 10.0, 2.0}, {10.0, -8.0, 3.0}, {-5.0, 30.0, 2.0}};
}

void BM_FastMarching200x200x60(benchmark::State& state) {
  const GridSnapshot& g = syntheticGrid();
  // The marching domain: every cell not occupied (free and unknown), so the whole grid is swept.
  std::vector<std::uint8_t> domain(g.occupancy.size());
  for (std::size_t i = 0; i < domain.size(); ++i) domain[i] = g.occupancy[i] < 0.9F;
  DistanceField field(DistanceField::Config{});
  const std::vector<Eigen::Vector3d> views = someViews();
  std::int64_t accepted = 0;
  for (auto _ : state) accepted = field.compute(g, domain, views).accepted_cells;
  state.SetItemsProcessed(state.iterations() * accepted);  // cells marched
  state.counters["cells"] = static_cast<double>(accepted);
}
BENCHMARK(BM_FastMarching200x200x60)->Unit(benchmark::kMillisecond);

// Baseline in the same run: a textbook Dijkstra (binary heap with stale entries, 6-connected,
// step h) over the same domain and the same seeds as BM_FastMarching200x200x60.
void BM_DijkstraBaseline200x200x60(benchmark::State& state) {
  const GridSnapshot& g = syntheticGrid();
  std::vector<std::uint8_t> domain(g.occupancy.size());
  for (std::size_t i = 0; i < domain.size(); ++i) domain[i] = g.occupancy[i] < 0.9F;
  const std::vector<Eigen::Vector3d> views = someViews();
  std::int64_t accepted = 0;
  for (auto _ : state) {
    std::vector<float> d(domain.size(), std::numeric_limits<float>::infinity());
    std::vector<std::uint8_t> done(domain.size(), 0);
    using E = std::pair<float, std::int32_t>;
    std::priority_queue<E, std::vector<E>, std::greater<>> q;
    for (const Eigen::Vector3d& v : views) {
      const auto idx = g.indexOf(v);
      if (idx && domain[static_cast<std::size_t>(*idx)]) {
        d[static_cast<std::size_t>(*idx)] = 0.0F;
        q.emplace(0.0F, static_cast<std::int32_t>(*idx));
      }
    }
    const std::int64_t stride[3] = {1, g.dims.x(), std::int64_t{g.dims.x()} * g.dims.y()};
    accepted = 0;
    while (!q.empty()) {
      const auto [v, cell] = q.top();
      q.pop();
      if (done[static_cast<std::size_t>(cell)]) continue;
      done[static_cast<std::size_t>(cell)] = 1;
      ++accepted;
      const Eigen::Vector3i c = g.unlinear(cell);
      for (int axis = 0; axis < 3; ++axis) {
        for (int dir = -1; dir <= 1; dir += 2) {
          if (c[axis] + dir < 0 || c[axis] + dir >= g.dims[axis]) continue;
          const auto nb = static_cast<std::size_t>(cell + dir * stride[axis]);
          const float nv = v + static_cast<float>(g.resolution_m);
          if (!done[nb] && domain[nb] && nv < d[nb]) {
            d[nb] = nv;
            q.emplace(nv, static_cast<std::int32_t>(nb));
          }
        }
      }
    }
    benchmark::DoNotOptimize(d.data());
  }
  state.SetItemsProcessed(state.iterations() * accepted);
  state.counters["cells"] = static_cast<double>(accepted);
}
BENCHMARK(BM_DijkstraBaseline200x200x60)->Unit(benchmark::kMillisecond);

void BM_FastMarchingSafeSet200x200x60(benchmark::State& state) {
  const GridSnapshot& g = syntheticGrid();
  SafeSet safe(SafeSet::Config{});
  safe.update(g);
  const std::vector<std::uint8_t> domain = safe.safeMask();
  DistanceField field(DistanceField::Config{});
  const std::vector<Eigen::Vector3d> views = someViews();
  std::int64_t accepted = 0;
  for (auto _ : state) accepted = field.compute(g, domain, views).accepted_cells;
  state.SetItemsProcessed(state.iterations() * accepted);
  state.counters["cells"] = static_cast<double>(accepted);
}
BENCHMARK(BM_FastMarchingSafeSet200x200x60)->Unit(benchmark::kMillisecond);

void BM_MctsReplan(benchmark::State& state) {
  const GridSnapshot& g = syntheticGrid();
  const MotionPrimitiveLibrary primitives{MotionPrimitiveLibrary::Config{}};
  SafeSet safe(SafeSet::Config{});
  safe.update(g);
  InformationReward::Config ic;
  ic.camera.beam_stride_px = static_cast<int>(state.range(1));
  ic.csqmi.tabulated_kernel = state.range(3) != 0;
  InformationReward info(ic);
  DistanceField field(DistanceField::Config{});
  field.compute(g, safe.safeMask(), someViews());
  ExplorationProblem::Config pc;
  pc.view_cache_entries = static_cast<int>(state.range(2));
  Mcts::Config mc;
  mc.horizon = static_cast<int>(state.range(0));
  const Mcts mcts(mc);
  std::int64_t iterations = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    ExplorationProblem problem(pc, g, primitives, safe, info, &field);  // one per replan
    const auto result = mcts.plan(problem, restState({10.0, 10.0, 2.0}, 0.3), TerminationCondition(mc.iterationBudget()), seed++);
    iterations += result.stats.iterations;
    benchmark::DoNotOptimize(result.reward);
  }
  state.SetItemsProcessed(iterations);  // MCTS iterations
  state.counters["budget"] = static_cast<double>(mc.iterationBudget());
  state.counters["beams"] = info.camera().beamCount();
}
// Arguments: horizon, beam stride (32 = the default 80 beams, 16 = 300 beams), prefix cache
// entries (0 = no cache: the baseline for the memo), tabulated CSQMI kernel (0 = std::exp).
BENCHMARK(BM_MctsReplan)
    ->Args({3, 32, 1024, 1})
    ->Args({3, 32, 1024, 0})
    ->Args({3, 32, 0, 1})
    ->Args({3, 16, 1024, 1})
    ->Args({5, 32, 1024, 1})
    ->Args({5, 32, 4096, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace murmur::planning

BENCHMARK_MAIN();

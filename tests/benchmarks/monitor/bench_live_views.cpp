// Cost of the monitor's live views per update: decoding what it overhears into ellipses, the
// dashboard's time series and its JSON, the terminal table. The budget they share with the
// evaluation grid is 25 % of one core for 3 robots (issue 7).
#include <benchmark/benchmark.h>

#include <cmath>

#include "monitor/app/live_history.h"
#include "monitor/team/team_map_view.h"
#include "monitor/terminal/terminal_view.h"

namespace murmur::monitor {
namespace {

MapEllipse ellipse(std::uint64_t i) {
  MapEllipse e;
  e.id = i;
  e.robot = 1 + static_cast<int>(i % 3);
  e.mean_W = Eigen::Vector3d(0.01 * static_cast<double>(i % 4000), std::sin(0.001 * static_cast<double>(i)), 1.0);
  e.cov_W << 0.04, 0.01, 0.0, 0.01, 0.02, 0.0, 0.0, 0.0, 0.01;
  return e;
}

void BM_TeamMapViewAddComponents(benchmark::State& state) {
  const auto n = static_cast<std::uint64_t>(state.range(0));
  for (auto _ : state) {
    TeamMapView view;  // a fresh view per batch: below its cap, every component is kept
    for (std::uint64_t i = 1; i <= n; ++i) benchmark::DoNotOptimize(view.addComponent(ellipse(i)));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_TeamMapViewAddComponents)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_EllipsesJson(benchmark::State& state) {
  TeamMapView view;
  for (std::uint64_t i = 1; i <= static_cast<std::uint64_t>(state.range(0)); ++i) view.addComponent(ellipse(i));
  for (auto _ : state) benchmark::DoNotOptimize(view.ellipsesJson(0, view.ellipseCount()).dump());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EllipsesJson)->Arg(1000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_LiveHistoryJson(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  LiveHistory history;  // full: 1200 points
  for (int t = 0; t < 1200; ++t) {
    LivePoint p;
    p.sim_s = 0.5 * t;
    for (int r = 1; r <= robots; ++r)
      for (const char* kind : {"map_delta", "view_delta", "telemetry"}) p.payload_bytes_per_s[r][kind] = 1000.0 + t;
    history.add(p);
  }
  for (auto _ : state) benchmark::DoNotOptimize(history.json().dump());
}
BENCHMARK(BM_LiveHistoryJson)->Arg(3)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_TerminalTable(benchmark::State& state) {
  LiveView v;
  v.duration_s = 60.0;
  v.explored_fraction = 0.3;
  for (int r = 1; r <= 16; ++r) v.robots.push_back({r, "exploring", 1.0, 0.1, 0.1, 0.0, 2.0, 1000, 20});
  for (auto _ : state) benchmark::DoNotOptimize(formatLiveTable(v));
}
BENCHMARK(BM_TerminalTable);

}  // namespace
}  // namespace murmur::monitor
BENCHMARK_MAIN();

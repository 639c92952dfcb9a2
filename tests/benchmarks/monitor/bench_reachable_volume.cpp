// The reachable volume (monitor/evaluation/reachable_volume.h) of a mine-sized world: a grid of
// 2-3 m tunnels through 250 x 330 x 3 m of rock (room-and-pillar: 10 north-south tunnels of
// 330 m and 11 east-west tunnels of 250 m, 6.05 km in all), walls faceted at 1 m and roughened
// by up to 5 cm (and at 0.25 m: a mesh as dense as a scanned or meshed mine), at the evaluation
// grid's 0.1 m (256 million cells in the box) and the default body radius 0.3 m. Time and memory
// of one computation from one seed; the mesh is built once, outside the timing. Also the shipped
// scenarios' worlds, set up as the monitor sets them up.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "common/config/scenario_document.h"
#include "monitor/app/monitor_config.h"
#include "monitor/evaluation/reachable_volume.h"
#include "tests/support/tunnel_grid_mesh.h"

namespace {

using murmur::monitor::CellLattice;
using murmur::monitor::ReachableVolume;
using murmur::scene::TriangleMesh;
using murmur::testing::TunnelGrid;
using murmur::testing::tunnelGridMesh;
using murmur::testing::tunnelLength_m;

/// A field of /proc/self/status in MB ("VmRSS:", "VmHWM:"; kB there); -1 if missing.
double statusField_MB(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size())) / 1024.0;
  return -1.0;
}

/// Resets the process's peak resident set to the current one (Linux: clear_refs 5), returns it, MB.
double resetPeakRss_MB() {
  std::ofstream("/proc/self/clear_refs") << "5";
  return statusField_MB("VmRSS:");
}

/// range(0): the world's scale in percent of 250 x 330 m (100: the mine; smaller for a quick look);
/// range(1): facets per metre of wall (1: 1 m walls and 2 m floors; 4: 0.25 m and 0.5 m, 16x the triangles).
void BM_ReachableTunnelGrid(benchmark::State& state) {
  TunnelGrid g;
  g.size_x_m *= static_cast<double>(state.range(0)) / 100.0;
  g.size_y_m *= static_cast<double>(state.range(0)) / 100.0;
  g.wall_facet_m /= static_cast<double>(state.range(1));
  g.floor_facet_m /= static_cast<double>(state.range(1));
  const TriangleMesh mesh = tunnelGridMesh(g, 20260611);
  const Eigen::AlignedBox3d box = mesh.bounds();
  CellLattice lattice;
  lattice.origin_W = box.min();
  lattice.resolution_m = 0.1;
  for (int a = 0; a < 3; ++a) lattice.dims[static_cast<std::size_t>(a)] = static_cast<long>(std::ceil(box.sizes()[a] / 0.1));
  const std::vector<Eigen::Vector3d> seeds{{0.5 * g.spacing_x_m, 0.5 * g.spacing_y_m, 1.5}};  // the first crossing
  std::optional<ReachableVolume> volume;
  double rss_growth_MB = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    volume.reset();
    const double rss_before_MB = resetPeakRss_MB();  // the mesh is built: the growth is the computation's
    state.ResumeTiming();
    volume = ReachableVolume::compute(mesh, lattice, box, seeds, ReachableVolume::Config{});
    benchmark::DoNotOptimize(volume->cellCount());
    rss_growth_MB = statusField_MB("VmHWM:") - rss_before_MB;
  }
  const murmur::monitor::ReachableStats& s = volume->stats();
  state.counters["triangles"] = static_cast<double>(mesh.triangleCount());
  state.counters["tunnel_km"] = tunnelLength_m(g) / 1000.0;
  state.counters["box_Mcells"] = static_cast<double>(lattice.cellCount()) * 1e-6;
  state.counters["reachable_m3"] = volume->volume_m3();
  state.counters["blocks_touched"] = static_cast<double>(s.blocks_touched);
  state.counters["blocks_kept"] = static_cast<double>(s.blocks_reachable);
  state.counters["distance_Mqueries"] = static_cast<double>(s.distance_queries) * 1e-6;
  state.counters["list_Mentries"] = static_cast<double>(s.triangle_block_pairs) * 1e-6;
  state.counters["peak_MB"] = static_cast<double>(s.peak_bytes) / 1e6;
  state.counters["kept_MB"] = static_cast<double>(s.kept_bytes) / 1e6;
  state.counters["peak_rss_growth_MB"] = rss_growth_MB;  // the process's peak resident set over the computation
}
/// A scenario's world as the monitor sets it up (its world, geofence and body radius; `overrides`
/// as --set gives them), seeded at the centre of the world's start region, or at `seed_W` for a
/// world without one.
void BM_ReachableScenario(benchmark::State& state, const std::string& scenario, Eigen::Vector3d seed_W,
                          const std::vector<std::string>& overrides) {
  murmur::monitor::MonitorConfig config;
  murmur::config::ScenarioDocument::loadFile(MURMUR_SOURCE_DIR "/deploy/scenarios/" + scenario, overrides).read(config);
  const murmur::scene::World world = murmur::scene::loadWorld(config.world);
  CellLattice lattice;
  lattice.origin_W = world.bounds_W.min();
  lattice.resolution_m = 0.1;
  for (int a = 0; a < 3; ++a) lattice.dims[static_cast<std::size_t>(a)] = static_cast<long>(std::ceil(world.bounds_W.sizes()[a] / 0.1));
  const Eigen::AlignedBox3d region = config.planning.hasGeofence()
                                         ? Eigen::AlignedBox3d(config.planning.geofence_min_m, config.planning.geofence_max_m)
                                         : world.bounds_W;
  if (world.start_region_W) seed_W = world.start_region_W->center();
  const std::vector<Eigen::Vector3d> seeds{seed_W};
  std::optional<ReachableVolume> volume;
  for (auto _ : state) {
    volume.reset();
    volume = ReachableVolume::compute(world.mesh, lattice, region, seeds, ReachableVolume::Config{config.sim.collision.radius_m});
  }
  if (volume->stats().seeds_used != 1) state.SkipWithError("the seed is not in free space");
  const murmur::monitor::ReachableStats& s = volume->stats();
  state.counters["triangles"] = static_cast<double>(world.mesh.triangleCount());
  state.counters["box_Mcells"] = static_cast<double>(lattice.cellCount()) * 1e-6;
  state.counters["reachable_m3"] = volume->volume_m3();
  state.counters["blocks_kept"] = static_cast<double>(s.blocks_reachable);
  state.counters["peak_MB"] = static_cast<double>(s.peak_bytes) / 1e6;
}
BENCHMARK_CAPTURE(BM_ReachableScenario, large_warehouse, "experiment_large_warehouse.yaml", Eigen::Vector3d(-27.0, -17.0, 1.0),
                  std::vector<std::string>{})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_ReachableScenario, tunnels, "tunnels.yaml", Eigen::Vector3d::Zero(), std::vector<std::string>{})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
// The same mine with every ceiling closed: its open ceilings let the flood out into the rock,
// which carries no triangles (docs/evaluation.md, "Worlds whose rock is empty").
BENCHMARK_CAPTURE(BM_ReachableScenario, tunnels_closed, "tunnels.yaml", Eigen::Vector3d::Zero(),
                  std::vector<std::string>{"world.tunnels.open_ceiling_fraction=0"})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_ReachableScenario, office, "office.yaml", Eigen::Vector3d::Zero(), std::vector<std::string>{})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

BENCHMARK(BM_ReachableTunnelGrid)->Args({100, 1})->Args({100, 4})->Args({25, 1})->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

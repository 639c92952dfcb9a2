// Grid, MC ray tracing and store benchmarks (one core). See docs/benchmarks/mapping_grid.md.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include "robot_agent/mapping/update/component_updater.h"
#include "robot_agent/mapping/update/mc_ray_tracer.h"
#include "robot_agent/mapping/update/novelty_filter.h"
#include "tests/robot_agent/mapping/gmm/random_components.h"
#include "tests/robot_agent/mapping/update/synthetic_frame.h"

namespace murmur::mapping {
namespace {

constexpr float kResolutionM = 0.1F;
constexpr float kBeamLengthM = 5.0F;
// Off the cell lattice, so that no beam starts on a cell boundary.
const Eigen::Vector3f kOrigin_W(0.013F, 0.027F, 1.531F);

// A 320x240 pinhole frame (90 x 73.7 deg) of beams all exactly 5 m long, ending in range.
std::vector<Eigen::Vector3f> fiveMetreFrame(int width, int height) {
  std::vector<Eigen::Vector3f> ends;
  const float f = 0.5F * static_cast<float>(width);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3f d(1.0F, (static_cast<float>(u) + 0.5F) / f - 1.0F,
                              (0.5F * static_cast<float>(height) - static_cast<float>(v) - 0.5F) / f);
      ends.push_back(kOrigin_W + kBeamLengthM * d.normalized());
    }
  return ends;
}

void BM_GridBeamIntegration(benchmark::State& state) {
  const auto ends = fiveMetreFrame(320, 240);
  const std::vector<std::uint8_t> in_range(ends.size(), 1);
  OccupancyGrid grid(OccupancyGrid::Config{}, Eigen::Vector3f(0.0F, 0.0F, 1.5F));
  const BeamBatch batch{kOrigin_W, ends, in_range};
  for (auto _ : state) {
    grid.integrate(batch);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ends.size()));
  state.counters["beams"] = static_cast<double>(ends.size());
}
BENCHMARK(BM_GridBeamIntegration)->Unit(benchmark::kMillisecond);

// Baseline in the same run: textbook Amanatides-Woo (accumulated crossing times, branchy axis
// choice) into a plain dense array with no circular indexing and no clipping, same frame.
void BM_DenseGridBaseline(benchmark::State& state) {
  const auto ends = fiveMetreFrame(320, 240);
  const OccupancyGrid::Config config;
  const int nx = config.size_x_cells;
  const int ny = config.size_y_cells;
  const int nz = config.size_z_cells;
  std::vector<std::int16_t> cells(static_cast<std::size_t>(nx) * ny * nz, 0);
  // Local frame: the box's min corner at the origin, the sensor at its centre.
  const Eigen::Vector3f shift(0.5F * nx * kResolutionM, 0.5F * ny * kResolutionM, 0.5F * nz * kResolutionM);
  const Eigen::Vector3f o = kOrigin_W - Eigen::Vector3f(0.0F, 0.0F, 1.5F) + shift;
  for (auto _ : state) {
    for (const auto& end : ends) {
      const Eigen::Vector3f e = end - Eigen::Vector3f(0.0F, 0.0F, 1.5F) + shift;
      const Eigen::Vector3f d = e - o;
      int c[3];
      int last[3];
      int step[3];
      float t_max[3];
      float t_delta[3];
      for (int i = 0; i < 3; ++i) {
        c[i] = static_cast<int>(std::floor(o[i] / kResolutionM));
        last[i] = static_cast<int>(std::floor(e[i] / kResolutionM));
        step[i] = d[i] > 0.0F ? 1 : -1;
        t_delta[i] = d[i] != 0.0F ? kResolutionM / std::fabs(d[i]) : 1e30F;
        t_max[i] = d[i] != 0.0F ? ((static_cast<float>(c[i] + (step[i] > 0 ? 1 : 0))) * kResolutionM - o[i]) / d[i] : 1e30F;
      }
      const int n = std::abs(last[0] - c[0]) + std::abs(last[1] - c[1]) + std::abs(last[2] - c[2]);
      const int stride[3] = {1, nx, nx * ny};
      std::size_t idx = static_cast<std::size_t>((c[2] * ny + c[1]) * nx + c[0]);
      for (int k = 0; k < n; ++k) {
        const int v = cells[idx] - 400;
        cells[idx] = static_cast<std::int16_t>(v < -2000 ? -2000 : v);
        const int a = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
        idx += static_cast<std::size_t>(step[a] * stride[a]);
        t_max[a] += t_delta[a];
      }
      const int v = cells[idx] + 850;
      cells[idx] = static_cast<std::int16_t>(v > 3500 ? 3500 : v);
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ends.size()));
}
BENCHMARK(BM_DenseGridBaseline)->Unit(benchmark::kMillisecond);

void octomapInsert(benchmark::State& state, bool discretize) {
  const auto ends = fiveMetreFrame(320, 240);
  octomap::Pointcloud cloud;
  for (const auto& e : ends) cloud.push_back(e.x(), e.y(), e.z());
  octomap::OcTree tree(kResolutionM);
  const octomap::point3d origin(kOrigin_W.x(), kOrigin_W.y(), kOrigin_W.z());
  for (auto _ : state) {
    tree.insertPointCloud(cloud, origin, -1.0, false, discretize);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ends.size()));
}
void BM_OctomapInsertPointCloud(benchmark::State& state) { octomapInsert(state, false); }
void BM_OctomapInsertPointCloudDiscretize(benchmark::State& state) { octomapInsert(state, true); }
BENCHMARK(BM_OctomapInsertPointCloud)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertPointCloudDiscretize)->Unit(benchmark::kMillisecond);

// The GMM of a 40 x 16 x 6 m hall mapped from 204 poses (every 2 m on three lines, four
// headings each), fitted per 13x13-pixel tile (~160 points per component, R_c of Sec. IV-A).
const GmmStore& hallStore() {
  static const GmmStore store = [] {
    test::Room hall;
    hall.min_W = Eigen::Vector3f(-19.95F, -7.95F, -0.05F);
    hall.max_W = Eigen::Vector3f(20.05F, 8.05F, 6.05F);
    hall.pillar_min_W = Eigen::Vector3f(4.55F, -0.45F, -0.05F);
    hall.pillar_max_W = Eigen::Vector3f(5.05F, 0.55F, 6.05F);
    GmmStore s;
    std::uint32_t counter = 0;
    for (int ix = -8; ix <= 8; ++ix)
      for (int iy = -1; iy <= 1; ++iy)
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector3f p(2.0F * ix + 0.013F, 4.0F * iy + 0.027F, 1.531F);
          const float yaw = static_cast<float>(k) * 0.5F * std::numbers::pi_v<float>;
          for (const auto& c : test::tileComponents(test::renderFrame(hall, p, yaw), 13, 1, counter)) s.insert(c);
        }
    return s;
  }();
  return store;
}

// Argument: mc.surface_core_sigma x 10 (0: beam by beam, 10: hits first, the default).
McRayTracer tracerWithCoreSigma(const benchmark::State& state) {
  McRayTracer::Config c;
  c.surface_core_sigma = static_cast<float>(state.range(0)) / 10.0F;
  return McRayTracer(c);
}

// One 0.1 m step of the robot (1 m/s at 30 Hz moves a cell every third frame): the box slides
// one cell in x, and the 1 x 160 x 64 slab that enters is filled from the GMM.
void BM_McRayTraceNewSlab(benchmark::State& state) {
  const GmmStore& store = hallStore();
  OccupancyGrid grid(OccupancyGrid::Config{}, Eigen::Vector3f(0.0F, 0.0F, 1.5F));
  const McRayTracer tracer = tracerWithCoreSigma(state);
  tracer.traceCells(store, grid.box(), 1, grid);
  const Eigen::Vector3i home = grid.box().min;
  int k = 0;
  McRayTracer::Stats stats;
  for (auto _ : state) {
    const ExposedSlabs slabs = grid.shiftTo(home + Eigen::Vector3i((k++ % 2 == 0) ? 1 : 0, 0, 0));
    stats = tracer.traceExposed(store, slabs, 1, grid);
  }
  state.counters["components"] = static_cast<double>(stats.components);
  state.counters["beams"] = static_cast<double>(stats.beams);
  state.counters["beams_in_slab"] = static_cast<double>(stats.beams_hitting);
  state.counters["store"] = static_cast<double>(store.size());
}
BENCHMARK(BM_McRayTraceNewSlab)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_McRayTraceWholeBox(benchmark::State& state) {
  const GmmStore& store = hallStore();
  OccupancyGrid grid(OccupancyGrid::Config{}, Eigen::Vector3f(0.0F, 0.0F, 1.5F));
  const McRayTracer tracer = tracerWithCoreSigma(state);
  McRayTracer::Stats stats;
  for (auto _ : state) {
    grid.clear();
    stats = tracer.traceCells(store, grid.box(), 1, grid);
  }
  state.counters["beams"] = static_cast<double>(stats.beams);
  state.counters["components"] = static_cast<double>(stats.components);
}
BENCHMARK(BM_McRayTraceWholeBox)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond);

// Standard deviations up to 0.25 m: the size of components fitted to ~160 depth points.
constexpr float kBenchMaxSdM = 0.25F;

void BM_StoreInsert(benchmark::State& state) {
  const auto components = test::randomComponents(static_cast<int>(state.range(0)), 50.0F, 1, kBenchMaxSdM);
  for (auto _ : state) {
    GmmStore store;
    for (const auto& c : components) store.insert(c);
    benchmark::DoNotOptimize(store.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_StoreInsert)->Arg(20000)->Unit(benchmark::kMillisecond);

// Box queries over a 100 x 100 x 100 m store: arg 0 = the local-grid box (16 x 16 x 6.4 m),
// arg 1 = a one-cell slab of it, arg 2 = a point (component matching).
void BM_StoreBoxQuery(benchmark::State& state) {
  GmmStore store;
  for (const auto& c : test::randomComponents(50000, 50.0F, 2, kBenchMaxSdM)) store.insert(c);
  const Eigen::Vector3f half = state.range(0) == 0   ? Eigen::Vector3f(8.0F, 8.0F, 3.2F)
                               : state.range(0) == 1 ? Eigen::Vector3f(0.05F, 8.0F, 3.2F)
                                                     : Eigen::Vector3f::Zero();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-45.0F, 45.0F);
  std::vector<const GmmStore::Entry*> out;
  std::size_t found = 0;
  for (auto _ : state) {
    const Eigen::Vector3f c(u(rng), u(rng), u(rng));
    store.queryBox(Aabb{c - half, c + half}, out);
    found += out.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["hits_per_query"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StoreBoxQuery)->Arg(0)->Arg(1)->Arg(2);

// The store of a robot late in a large-warehouse run (about 54,000 components, session 13):
// means in a 60 x 40 x 10 m hall, sensor origins up to 8 m per axis away. Arg 0 = a point
// query (component matching, Sec. IV-B3), arg 1 = the beam query of one entering slab of the
// local grid (0.1 x 16 x 6.4 m; the refill, Sec. IV-B1): its search box, grown by the longest
// beam, spans about 11,000 cells of the 24,000 the index holds, and the store chooses between
// walking them and testing every entry (GmmStore::Config::scan_cell_cost).
void BM_StoreWarehouseQuery(benchmark::State& state) {
  GmmStore store;
  for (GaussianComponent c : test::randomComponents(54000, 1.0F, 4, kBenchMaxSdM)) {
    const Eigen::Vector3f unit = c.mean_W;  // in [-1, 1]^3
    const Eigen::Vector3f reach = (c.origin_W - c.mean_W) * (8.0F / 2.5F);
    c.mean_W = Eigen::Vector3f(30.0F * unit.x(), 20.0F * unit.y(), 5.0F + 5.0F * unit.z());
    c.origin_W = c.mean_W + reach;
    store.insert(c);
  }
  const bool beam = state.range(0) == 1;
  const Eigen::Vector3f half = beam ? Eigen::Vector3f(0.05F, 8.0F, 3.2F) : Eigen::Vector3f::Zero();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(-25.0F, 25.0F), uy(-15.0F, 15.0F), uz(1.0F, 9.0F);
  std::vector<const GmmStore::Entry*> out;
  std::size_t found = 0;
  for (auto _ : state) {
    const Eigen::Vector3f c(ux(rng), uy(rng), uz(rng));
    if (beam) {
      store.queryBeamBox(Aabb{c - half, c + half}, out);
    } else {
      store.queryBox(Aabb{c - half, c + half}, out);
    }
    found += out.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["hits_per_query"] = static_cast<double>(found) / static_cast<double>(state.iterations());
  state.counters["store"] = static_cast<double>(store.size());
}
BENCHMARK(BM_StoreWarehouseQuery)->Arg(0)->Arg(1);

// Sec. IV-B2 and IV-B3 on a 160x120 frame into a grid that has seen it once.
void BM_NoveltyAndComponentUpdate(benchmark::State& state) {
  const test::Room room;
  const Eigen::Vector3f p(0.0F, 0.0F, 1.5F);
  const test::Frame seen = test::renderFrame(room, p, 0.0F);
  const test::Frame frame = test::renderFrame(room, p + Eigen::Vector3f(0.02F, 0.01F, 0.0F), 0.2F);
  GmmStore store;
  std::uint32_t counter = 0;
  for (const auto& c : test::tileComponents(seen, 13, 1, counter)) store.insert(c);
  OccupancyGrid grid(OccupancyGrid::Config{}, p);
  grid.integrate(seen.batch());
  const NoveltyFilter novelty;
  const ComponentUpdater updater;
  std::size_t novel = 0;
  for (auto _ : state) {
    const auto n = novelty.evaluate(grid, frame.batch());
    const auto r = updater.match(frame.batch(), n.novel, n.free_space, store);
    for (const SupportIncrement& s : r.raised) store.addSupport(s.id, s.delta);  // supports only grow
    novel = n.novel.size();
    benchmark::DoNotOptimize(r.matched_points);
  }
  state.counters["novel"] = static_cast<double>(novel);
}
BENCHMARK(BM_NoveltyAndComponentUpdate)->Unit(benchmark::kMillisecond);

// The pipeline's step 3 (Sec. IV-B2 novelty against the pre-frame grid, then the frame into the
// grid) on a 160x120 frame into a grid that has seen a neighbouring frame: two walks per beam
// (NoveltyFilter::evaluate, then OccupancyGrid::integrate; session 4) against one
// (integrateWithChanges + select; bit-identical, tests/robot_agent/mapping/update). The grid is
// restored before each iteration (untimed).
void noveltyAndIntegrate(benchmark::State& state, bool one_walk) {
  const test::Room room;
  const Eigen::Vector3f p(0.0F, 0.0F, 1.5F);
  const test::Frame seen = test::renderFrame(room, p, 0.0F);
  const test::Frame frame = test::renderFrame(room, p + Eigen::Vector3f(0.02F, 0.01F, 0.0F), 0.2F);
  OccupancyGrid before(OccupancyGrid::Config{}, p);
  before.integrate(seen.batch());
  OccupancyGrid grid = before;
  const NoveltyFilter novelty;
  std::vector<BeamEntropyChange> changes;
  std::size_t novel = 0;
  for (auto _ : state) {
    state.PauseTiming();
    grid = before;
    state.ResumeTiming();
    if (one_walk) {
      grid.integrateWithChanges(frame.batch(), changes);
      novel = novelty.select(changes).novel.size();
    } else {
      novel = novelty.evaluate(grid, frame.batch()).novel.size();
      grid.integrate(frame.batch());
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(frame.ends_W.size()));
  state.counters["novel"] = static_cast<double>(novel);
}
void BM_NoveltyThenIntegrate(benchmark::State& state) { noveltyAndIntegrate(state, false); }
void BM_NoveltyAndIntegrateOneWalk(benchmark::State& state) { noveltyAndIntegrate(state, true); }
BENCHMARK(BM_NoveltyThenIntegrate)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NoveltyAndIntegrateOneWalk)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace murmur::mapping

BENCHMARK_MAIN();

// Merge throughput: components per second a robot ingests from teammates on one core
// (issue 5 target: >= 1 M/s, so that 30 robots never make ingest the bottleneck).
// Three levels: the merger alone (validation + support ledger), merger + global GMM store
// (hash map + spatial index), and the whole MappingNode::onRemote path (also the incremental
// digests), with components outside the local box (no ray tracing: that cost belongs to the
// grid benchmarks and only hits the few components near the robot).

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "robot_agent/app/mapping_node.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/pipeline/component_quantizer.h"
#include "robot_agent/sharing/team_map_merger.h"

namespace {

using murmur::mapping::ComponentId;
using murmur::mapping::GaussianComponent;
using murmur::sharing::TeamDelta;

constexpr int kDeltas = 100;
constexpr int kPerDelta = 1000;  // a large catch-up chunk; fresh deltas hold tens

/// Deltas of robot 2: components spread over a 100 m warehouse far from robot 1's box.
const std::vector<TeamDelta>& deltas() {
  static const std::vector<TeamDelta> all = [] {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> pos(50.0F, 150.0F);
    std::uniform_real_distribution<float> sd(0.02F, 0.3F);
    std::vector<TeamDelta> out;
    std::uint32_t counter = 0;
    for (int d = 0; d < kDeltas; ++d) {
      TeamDelta delta;
      delta.sender = 2;
      delta.incarnation = 1;
      delta.seq = static_cast<std::uint32_t>(d + 1);
      const Eigen::Vector3f origin(pos(rng), pos(rng) - 40.0F, 1.5F);
      for (int i = 0; i < kPerDelta; ++i) {
        GaussianComponent c;
        c.id = ComponentId::make(2, 1, ++counter);
        c.support = 100.0F;
        c.origin_W = origin;
        c.mean_W = origin + Eigen::Vector3f(sd(rng) * 20.0F, sd(rng) * 20.0F, sd(rng));
        c.covariance = Eigen::Vector3f(sd(rng), sd(rng), sd(rng)).cwiseAbs2().asDiagonal();
        delta.added.push_back(*murmur::mapping::component_quantizer::snap(c));
      }
      out.push_back(std::move(delta));
    }
    return out;
  }();
  return all;
}

/// Baseline: the least any ingest costs, one hash-map insert of each component by id.
void BM_HashMapInsertBaseline(benchmark::State& state) {
  const auto& input = deltas();
  for (auto _ : state) {
    std::unordered_map<std::uint64_t, GaussianComponent> map;
    for (const TeamDelta& d : input)
      for (const GaussianComponent& c : d.added) map.emplace(c.id.value, c);
    benchmark::DoNotOptimize(map.size());
  }
  state.SetItemsProcessed(state.iterations() * kDeltas * kPerDelta);
}
BENCHMARK(BM_HashMapInsertBaseline)->Unit(benchmark::kMillisecond);

void BM_MergerOnly(benchmark::State& state) {
  const auto& input = deltas();
  for (auto _ : state) {
    murmur::sharing::TeamMapMerger merger(murmur::sharing::TeamMapMerger::Config{}, 1, 3, 1);
    std::unordered_set<std::uint64_t> known;
    known.reserve(kDeltas * kPerDelta);
    for (const TeamDelta& d : input) {
      const murmur::sharing::MergeResult r = merger.merge(d, [&](ComponentId id) { return known.count(id.value) > 0; });
      for (const GaussianComponent& c : r.new_components) known.insert(c.id.value);
      benchmark::DoNotOptimize(r.new_components.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * kDeltas * kPerDelta);
}
BENCHMARK(BM_MergerOnly)->Unit(benchmark::kMillisecond);

void BM_MergerAndStore(benchmark::State& state) {
  const auto& input = deltas();
  for (auto _ : state) {
    murmur::sharing::TeamMapMerger merger(murmur::sharing::TeamMapMerger::Config{}, 1, 3, 1);
    murmur::mapping::GmmStore store;
    for (const TeamDelta& d : input) {
      const murmur::sharing::MergeResult r = merger.merge(d, [&](ComponentId id) { return store.find(id) != nullptr; });
      for (const GaussianComponent& c : r.new_components) store.insert(c);
    }
    benchmark::DoNotOptimize(store.size());
  }
  state.SetItemsProcessed(state.iterations() * kDeltas * kPerDelta);
}
BENCHMARK(BM_MergerAndStore)->Unit(benchmark::kMillisecond);

void BM_MappingNodeOnRemote(benchmark::State& state) {
  const auto& input = deltas();
  for (auto _ : state) {
    state.PauseTiming();
    auto node = std::make_unique<murmur::robot_agent::MappingNode>(
        murmur::mapping::FrameMapper::Config{}, murmur::sharing::TeamMapMerger::Config{}, murmur::sharing::MapOutbox::Config{},
        murmur::sharing::TeamSync::Config{}, 0.0, 1, 1, 3, murmur::mapping::FrameMapper::TimeSource{});
    state.ResumeTiming();
    for (const TeamDelta& d : input) node->onRemote(d, 0, 0.0);
    benchmark::DoNotOptimize(node->digest());
    state.PauseTiming();
    node.reset();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * kDeltas * kPerDelta);
}
BENCHMARK(BM_MappingNodeOnRemote)->Unit(benchmark::kMillisecond);

/// Re-delivery (a catch-up of what is already held): validation and the duplicate check only.
void BM_MappingNodeDuplicates(benchmark::State& state) {
  const auto& input = deltas();
  murmur::robot_agent::MappingNode node(murmur::mapping::FrameMapper::Config{}, murmur::sharing::TeamMapMerger::Config{},
                                        murmur::sharing::MapOutbox::Config{}, murmur::sharing::TeamSync::Config{}, 0.0, 1, 1,
                                        3, murmur::mapping::FrameMapper::TimeSource{});
  for (const TeamDelta& d : input) node.onRemote(d, 0, 0.0);
  for (auto _ : state)
    for (const TeamDelta& d : input) node.onRemote(d, 0, 0.0);
  state.SetItemsProcessed(state.iterations() * kDeltas * kPerDelta);
}
BENCHMARK(BM_MappingNodeDuplicates)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

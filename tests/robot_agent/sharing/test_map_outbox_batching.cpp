#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include "robot_agent/sharing/map_outbox.h"

// Batching several frames into one MapDelta (network.outbox.batch_frames): fewer deltas (each
// costs about 150 B of RTPS/UDP headers per reader on the wire), the same final values,
// never an older value after a newer one, within the IDL bounds of idl/map_delta.idl.

namespace murmur::sharing {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

constexpr double kFrameS = 0.1;  // 10 Hz camera, wall seconds per frame in these tests

GaussianComponent component(std::uint16_t robot, std::uint32_t counter, const Eigen::Vector3f& origin_W) {
  GaussianComponent c;
  c.id = ComponentId::make(robot, 1, counter);
  c.support = 10.0F;
  c.origin_W = origin_W;
  return c;
}

/// A teammate's view of what arrived: every value per id, in arrival order.
struct Receiver {
  std::map<std::uint64_t, std::vector<float>> values;
  std::vector<std::uint32_t> component_order;  ///< own counters in arrival order
  std::size_t deltas = 0;

  void take(const TeamDelta& d) {
    ++deltas;
    for (const GaussianComponent& c : d.added) {
      component_order.push_back(c.id.counter());
      values[c.id.value].push_back(c.support);
    }
    for (const SupportChange& s : d.supports) values[s.id.value].push_back(s.support);
  }
};

struct StreamRun {
  Receiver received;
  std::map<std::uint64_t, float> newest;  ///< what the robot last set per id
  std::size_t deltas_while_mapping = 0;
  MapOutbox::SentBytes sent;
  bool empty_at_end = false;
};

/// 300 frames (30 s): 0-5 new components per frame, 25 support raises per frame on random
/// own components and 5 on a teammate's, then 3 quiet seconds. Fixed-seed LCG.
StreamRun runStream(int batch_frames) {
  MapOutbox::Config config;
  config.batch_frames = batch_frames;
  MapOutbox outbox(config, 0.0);
  StreamRun run;
  std::uint32_t state = 2024;
  auto draw = [&](std::uint32_t n) {
    state = state * 1664525U + 1013904223U;
    return (state >> 8) % n;
  };
  std::vector<ComponentId> own;
  std::uint32_t counter = 0;
  for (int f = 0; f < 300 + 30; ++f) {
    const double t = kFrameS * f;
    if (f < 300) {
      std::vector<GaussianComponent> fresh;
      const std::uint32_t n = draw(6);
      const Eigen::Vector3f origin_W(static_cast<float>(f), 0.0F, 1.0F);
      for (std::uint32_t k = 0; k < n; ++k) fresh.push_back(component(1, ++counter, origin_W));
      for (const GaussianComponent& c : fresh) {
        own.push_back(c.id);
        run.newest[c.id.value] = c.support;
      }
      outbox.addComponents(fresh);
      for (int u = 0; u < 30 && !own.empty(); ++u) {
        const ComponentId id = u < 25 ? own[draw(static_cast<std::uint32_t>(own.size()))]
                                      : ComponentId::make(2, 1, 1 + draw(40));
        float& value = run.newest[id.value];
        value = std::max(value, 10.0F) * (1.0F + 0.05F * static_cast<float>(1 + draw(8)));  // supports only rise
        outbox.setOwnSupport(id, value);
      }
    }
    while (std::optional<TeamDelta> d = outbox.next(t)) {
      run.received.take(*d);
      if (f < 300) ++run.deltas_while_mapping;
    }
  }
  run.sent = outbox.sent();
  run.empty_at_end = outbox.empty();
  return run;
}

void expectExactAndInOrder(const StreamRun& run) {
  EXPECT_TRUE(run.empty_at_end);
  for (std::size_t i = 0; i < run.received.component_order.size(); ++i)
    ASSERT_EQ(run.received.component_order[i], i + 1) << "components leave in order, each once";
  for (const auto& [id, value] : run.newest) {
    const auto it = run.received.values.find(id);
    ASSERT_NE(it, run.received.values.end()) << "id " << id << " never arrived";
    EXPECT_EQ(it->second.back(), value) << "id " << id << ": the last value to arrive is the newest";
    for (std::size_t k = 1; k < it->second.size(); ++k)
      EXPECT_GT(it->second[k], it->second[k - 1]) << "id " << id << ": an older value after a newer one";
  }
}

TEST(MapOutboxBatching, BatchingCutsTheDeltasAndKeepsEveryFinalValue) {
  const StreamRun per_frame = runStream(1);
  const StreamRun batched = runStream(10);
  expectExactAndInOrder(per_frame);
  expectExactAndInOrder(batched);
  EXPECT_GE(per_frame.deltas_while_mapping, 290U);
  EXPECT_LE(batched.deltas_while_mapping, 300U / 10U + 1U) << "one delta per 10 frames while mapping";
  EXPECT_LE(batched.sent.deltas * 8, per_frame.sent.deltas);
  EXPECT_LT(batched.sent.supports, per_frame.sent.supports) << "raises within a batch coalesce";
  const auto total = [](const MapOutbox::SentBytes& s) {
    return s.overhead_bytes + s.component_bytes + s.support_bytes;
  };
  EXPECT_LT(total(batched.sent) * 10, total(per_frame.sent) * 7) << "at least 30 % fewer estimated map bytes";
  RecordProperty("deltas_per_frame", std::to_string(per_frame.sent.deltas));
  RecordProperty("deltas_batched", std::to_string(batched.sent.deltas));
  RecordProperty("bytes_per_frame", std::to_string(total(per_frame.sent)));
  RecordProperty("bytes_batched", std::to_string(total(batched.sent)));
}

TEST(MapOutboxBatching, APartialBatchGoesOutOnceFramesStop) {
  MapOutbox::Config config;
  config.batch_frames = 10;
  config.batch_idle_s = 1.0;
  MapOutbox outbox(config, 0.0);
  for (int f = 0; f < 3; ++f) {
    outbox.addComponents({component(1, static_cast<std::uint32_t>(f + 1), Eigen::Vector3f(static_cast<float>(f), 0, 0))});
    EXPECT_FALSE(outbox.next(kFrameS * f)) << "frame " << f << ": the batch is not complete";
  }
  EXPECT_FALSE(outbox.empty()) << "the partial batch waits (the drain waits for it)";
  EXPECT_FALSE(outbox.next(0.2 + 0.9)) << "0.9 s after the last frame";
  const std::optional<TeamDelta> d = outbox.next(0.2 + 1.0);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->added.size(), 3U);
  EXPECT_TRUE(outbox.empty());
}

TEST(MapOutboxBatching, TheTenthFrameReleasesTheBatch) {
  MapOutbox outbox(MapOutbox::Config{}, 0.0);
  for (int f = 0; f < 9; ++f) {
    outbox.addComponents({component(1, static_cast<std::uint32_t>(f + 1), Eigen::Vector3f(static_cast<float>(f), 0, 0))});
    ASSERT_FALSE(outbox.next(kFrameS * f));
  }
  outbox.addComponents({});  // a frame without components still counts
  const std::optional<TeamDelta> d = outbox.next(0.9);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->added.size(), 9U);
  EXPECT_EQ(outbox.framesInBatch(), 0);
}

struct Bounds {
  std::size_t components = 0, origins = 0, owners = 0, per_owner = 0;
};

Bounds boundsOf(const TeamDelta& d) {
  Bounds b;
  b.components = d.added.size();
  for (std::size_t i = 0; i < d.added.size(); ++i)
    if (i == 0 || d.added[i].origin_W != d.added[i - 1].origin_W) ++b.origins;
  std::map<std::uint32_t, std::size_t> owners;
  for (const SupportChange& s : d.supports) ++owners[static_cast<std::uint32_t>(s.id.value >> 32)];
  b.owners = owners.size();
  for (const auto& [owner, n] : owners) b.per_owner = std::max(b.per_owner, n);
  return b;
}

void expectWithinIdl(const TeamDelta& d) {
  const Bounds b = boundsOf(d);
  EXPECT_LE(b.components, 8192U);
  EXPECT_LE(b.origins, 255U);
  EXPECT_LE(b.owners, 64U);
  EXPECT_LE(b.per_owner, 16384U);
}

TEST(MapOutboxBatching, AFullBatchGoesOutEarlyWithinTheIdlBounds) {
  MapOutbox::Config config;
  config.batch_frames = 255;
  config.max_delta_bytes = 4'000'000;  // so that the IDL bounds, not the byte size, cut the deltas
  config.bulk_chunk_bytes = 4000;
  MapOutbox outbox(config, 0.0);
  // One frame: 10,000 components, 20,000 raises of own components and one on each of 70 owners.
  std::vector<GaussianComponent> big;
  for (std::uint32_t i = 1; i <= 10000; ++i) big.push_back(component(1, i, Eigen::Vector3f(0, 0, 1)));
  outbox.addComponents(big);
  for (std::uint32_t i = 1; i <= 20000; ++i) outbox.setOwnSupport(ComponentId::make(1, 2, i), 20.0F);
  for (std::uint16_t r = 2; r < 72; ++r) outbox.setOwnSupport(ComponentId::make(r, 1, 1), 20.0F);
  std::set<std::uint64_t> components, supports;
  int deltas = 0;
  while (std::optional<TeamDelta> d = outbox.next(0.0)) {  // one frame of 255: early, because full
    expectWithinIdl(*d);
    for (const GaussianComponent& c : d->added) components.insert(c.id.value);
    for (const SupportChange& s : d->supports) supports.insert(s.id.value);
    ++deltas;
  }
  EXPECT_GE(deltas, 2);
  EXPECT_EQ(components.size(), 10000U);
  EXPECT_EQ(supports.size(), 20070U);
  EXPECT_TRUE(outbox.empty());

  // 600 frames of one component each, each frame its own origin: at most 255 origins a delta.
  MapOutbox frames(config, 0.0);
  std::size_t arrived = 0;
  for (int f = 0; f < 600; ++f) {
    frames.addComponents({component(1, static_cast<std::uint32_t>(f + 1), Eigen::Vector3f(static_cast<float>(f), 0, 0))});
    while (std::optional<TeamDelta> d = frames.next(kFrameS * f)) {
      expectWithinIdl(*d);
      EXPECT_EQ(boundsOf(*d).origins, 255U) << "a delta every 255 frames";
      arrived += d->added.size();
    }
  }
  EXPECT_EQ(arrived, 510U);
  while (std::optional<TeamDelta> d = frames.next(600 * kFrameS + 1.0)) arrived += d->added.size();
  EXPECT_EQ(arrived, 600U) << "the rest goes out once the frames stop";
}

TEST(MapOutboxBatching, UnderACapTheBatchStillDrainsEverything) {
  MapOutbox outbox(MapOutbox::Config{}, 5000.0);  // 4 kB/s for the map
  std::uint32_t counter = 0;
  std::size_t arrived = 0;
  for (int f = 0; f < 600; ++f) {
    const double t = kFrameS * f;
    if (f < 300) {
      std::vector<GaussianComponent> fresh;
      for (int k = 0; k < 20; ++k) fresh.push_back(component(1, ++counter, Eigen::Vector3f(static_cast<float>(f), 0, 0)));
      outbox.addComponents(fresh);  // 5.6 kB/s: above the budget for 30 s
    }
    while (std::optional<TeamDelta> d = outbox.next(t)) {
      expectWithinIdl(*d);
      arrived += d->added.size();
    }
  }
  EXPECT_EQ(arrived, counter);
  EXPECT_TRUE(outbox.empty());
}

TEST(MapOutboxBatching, BadBatchSettingsAreNamed) {
  MapOutbox::Config config;
  config.batch_frames = 0;
  config.batch_idle_s = 0.0;
  config::Issues issues;
  config.validate(issues);
  std::set<std::string> keys;
  for (const config::Issues::Issue& i : issues.all()) keys.insert(i.key);
  EXPECT_EQ(keys, (std::set<std::string>{"batch_frames", "batch_idle_s"}));
  config.batch_frames = 256;  // more frames than MapDelta has origins
  config.batch_idle_s = 1.0;
  config::Issues again;
  config.validate(again);
  ASSERT_EQ(again.all().size(), 1U);
  EXPECT_EQ(again.all()[0].key, "batch_frames");
  config::Issues none;
  MapOutbox::Config{}.validate(none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace murmur::sharing

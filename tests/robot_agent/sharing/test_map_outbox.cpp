#include <gtest/gtest.h>

#include <algorithm>
#include <unordered_map>

#include "robot_agent/sharing/map_outbox.h"

namespace murmur::sharing {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

std::vector<GaussianComponent> frame(std::uint32_t first, int n) {
  std::vector<GaussianComponent> out;
  for (int i = 0; i < n; ++i) {
    GaussianComponent c;
    c.id = ComponentId::make(1, 1, first + static_cast<std::uint32_t>(i));
    c.support = 160.0F;
    c.origin_W = Eigen::Vector3f(static_cast<float>(first), 0.0F, 1.0F);
    out.push_back(c);
  }
  return out;
}

// A delta per frame (batch_frames = 1, the behaviour before batching; batching itself is
// test_map_outbox_batching's).
MapOutbox::Config perFrame() {
  MapOutbox::Config config;
  config.batch_frames = 1;
  return config;
}

TEST(MapOutbox, UnlimitedLinkReleasesEverythingAtOnce) {
  MapOutbox outbox(perFrame(), 0.0);
  outbox.addComponents(frame(1, 100));
  outbox.setOwnSupport(ComponentId::make(2, 1, 5), 12.0F);
  const auto delta = outbox.next(0.0);
  ASSERT_TRUE(delta);
  EXPECT_EQ(delta->added.size(), 100U);
  EXPECT_EQ(delta->supports.size(), 1U);
  EXPECT_FALSE(outbox.next(0.0));
}

TEST(MapOutbox, CapIsRespectedAndNothingIsLostOrReordered) {
  const double link = 20000.0;
  MapOutbox::Config config;
  MapOutbox outbox(config, link);
  std::uint32_t next_counter = 1;
  double sent_bytes = 0.0;
  std::uint32_t expected = 1;
  // Produce 3x more than the link carries for 20 s, then stop and let it drain.
  for (int step = 0; step <= 1000; ++step) {  // 100 s: 1.1 MB at 16 kB/s needs about 70 s
    const double t = 0.1 * step;
    if (t < 20.0) {
      outbox.addComponents(frame(next_counter, 200));  // 200 * 28 B * 10 Hz = 56 kB/s
      next_counter += 200;
      // Supports of already-queued components are coalesced into them.
      outbox.setOwnSupport(ComponentId::make(1, 1, next_counter - 1), 999.0F);
    }
    while (auto delta = outbox.next(t)) {
      for (const GaussianComponent& c : delta->added) {
        ASSERT_EQ(c.id.counter(), expected) << "components leave in order, none dropped";
        ++expected;
      }
      sent_bytes += config.overhead_bytes_per_delta + wire::kComponentBytes * delta->added.size() +
                    wire::kSupportBytes * delta->supports.size();
    }
    if (t > 1.0) {
      ASSERT_LE(sent_bytes, link * config.budget_fraction * t + config.max_delta_bytes) << "at t = " << t;
    }
    // Waiting is bounded by what was produced (the map), not by time.
    ASSERT_LE(outbox.pendingComponents(), next_counter);
    ASSERT_EQ(outbox.pendingSupports(), 0U) << "supports of unsent components ride along";
  }
  EXPECT_EQ(expected, next_counter) << "everything pending was delivered once production stopped";
  EXPECT_EQ(outbox.pendingBytes(), 0U);
}

TEST(MapOutbox, SupportUpdatesAreCoalescedPerComponent) {
  MapOutbox outbox(MapOutbox::Config{}, 0.0);
  for (int i = 0; i < 100; ++i) outbox.setOwnSupport(ComponentId::make(2, 1, 3), static_cast<float>(i));
  outbox.setOwnSupport(ComponentId::make(2, 1, 4), 7.0F);
  EXPECT_EQ(outbox.pendingSupports(), 2U);
  const auto delta = outbox.next(0.0);
  ASSERT_TRUE(delta);
  ASSERT_EQ(delta->supports.size(), 2U);
  EXPECT_FLOAT_EQ(delta->supports[0].support, 99.0F) << "only the newest value is sent";
}

// Issue 5, item 4: production above the cap for many periods. The map grows for 60 s, then
// stops growing while every frame keeps raising supports (2.5x the budget) for 4 more
// minutes, and a full catch-up is requested every 10 s. What waits must stay within one
// map's worth (unsent components x component size + components x update size + one pending
// catch-up), however long production exceeds the budget; once production stops, everything
// is delivered, each support at its newest value.
TEST(MapOutbox, PendingBytesStayBoundedByTheMapUnderSustainedOverload) {
  constexpr double kLink = 20000.0;  // bytes/s
  constexpr double kPeriodS = 0.1;   // one frame
  constexpr double kGrowS = 60.0;
  constexpr double kProduceS = 300.0;
  constexpr int kNewPerFrame = 60;        // 16.8 kB/s of components alone: above the 16 kB/s budget
  constexpr int kUpdatesPerFrame = 500;  // 40 kB/s of support updates
  constexpr std::uint32_t kBulkTag = 7;
  MapOutbox outbox(MapOutbox::Config{}, kLink);
  std::vector<GaussianComponent> map;  // what the robot holds of its own
  std::unordered_map<std::uint64_t, float> newest;   // newest support the robot set
  std::unordered_map<std::uint64_t, float> received; // what a teammate would hold
  std::uint32_t state = 12345;  // fixed-seed LCG: which components get support
  std::size_t peak_late = 0;    // largest pending after the map stopped growing
  std::size_t peak_early = 0;   // largest pending while it grew
  auto take = [&](const TeamDelta& d) {
    for (const GaussianComponent& c : d.added) received[c.id.value] = std::max(received[c.id.value], c.support);
    for (const SupportChange& s : d.supports) received[s.id.value] = std::max(received[s.id.value], s.support);
  };
  double produced_bytes = 0.0;
  std::size_t bulk_bound = 0;
  std::size_t bulk_bound_size = 0;
  const int steps = static_cast<int>(kProduceS / kPeriodS);
  for (int step = 0; step < steps + 20000; ++step) {
    const double t = kPeriodS * step;
    if (step < steps) {
      if (t < kGrowS) {
        std::vector<GaussianComponent> fresh = frame(static_cast<std::uint32_t>(map.size() + 1), kNewPerFrame);
        for (GaussianComponent& c : fresh) newest[c.id.value] = c.support;
        outbox.addComponents(fresh);
        map.insert(map.end(), fresh.begin(), fresh.end());
        produced_bytes += kNewPerFrame * wire::kComponentBytes;
      }
      for (int u = 0; u < kUpdatesPerFrame; ++u) {
        state = state * 1664525U + 1013904223U;
        GaussianComponent& c = map[state % map.size()];
        c.support += 1.0F;  // supports only grow
        newest[c.id.value] = c.support;
        outbox.setOwnSupport(c.id, c.support);
      }
      produced_bytes += kUpdatesPerFrame * wire::kSupportBytes;
      if (step % 100 == 0) outbox.addBulk(kBulkTag, map, {}, 0);  // a re-send of the whole map
    }
    while (auto d = outbox.next(t)) take(*d);
    if (map.size() != bulk_bound_size) {
      // One pending catch-up of the whole map: its chunks, as an idle outbox holds them.
      MapOutbox idle(MapOutbox::Config{}, kLink);
      idle.addBulk(kBulkTag, map, {}, 0);
      bulk_bound = idle.pendingBytes();
      bulk_bound_size = map.size();
    }
    const std::size_t bound =
        outbox.pendingComponents() * wire::kComponentBytes + map.size() * wire::kSupportBytes + bulk_bound;
    ASSERT_LE(outbox.pendingBytes(), bound) << "at t = " << t;
    ASSERT_LE(outbox.pendingSupports(), map.size()) << "at t = " << t;
    if (t < kGrowS) peak_early = std::max(peak_early, outbox.pendingBytes());
    if (t > kGrowS + 60.0 && step < steps) peak_late = std::max(peak_late, outbox.pendingBytes());
    if (step >= steps && outbox.empty()) break;
  }
  // Production exceeded the budget 2.5-fold for 4 minutes: 13 MB produced, while what waits
  // never exceeded about one map's worth (36,000 components of 28 B + 8 B, plus one catch-up).
  EXPECT_GT(produced_bytes, 10e6);
  EXPECT_LE(peak_late, map.size() * (wire::kComponentBytes + wire::kSupportBytes) * 2);
  RecordProperty("pending_peak_growing_bytes", std::to_string(peak_early));
  RecordProperty("pending_peak_late_bytes", std::to_string(peak_late));
  // Bandwidth returned (production stopped): everything was delivered at its newest value.
  EXPECT_TRUE(outbox.empty());
  ASSERT_EQ(received.size(), map.size());
  for (const auto& [id, support] : newest) EXPECT_EQ(received[id], support) << "component " << id;
}

// Supports rise a little with almost every frame. With the relative threshold, small rises
// wait for the periodic flush; the team's values never lag by more than the threshold (in
// between flushes), and once the robot is quiet every value arrives exactly.
struct ThresholdRun {
  std::size_t supports_sent = 0;
  std::uint64_t support_bytes = 0;
  bool exact = false;
  double worst_lag = 0.0;  ///< largest (true - held by the team) / true seen after a release
};

ThresholdRun runThreshold(double threshold) {
  constexpr double kTolerance = 1e-6;
  MapOutbox::Config config = perFrame();
  config.support_min_relative_change = threshold;
  config.support_flush_period_s = 2.0;
  MapOutbox outbox(config, 0.0);
  std::unordered_map<ComponentId, float> truth, team;  // the team keeps the max (grow-only)
  const auto release = [&](double t) {
    while (auto delta = outbox.next(t)) {
      for (const GaussianComponent& c : delta->added) team[c.id] = std::max(team[c.id], c.support);
      for (const SupportChange& u : delta->supports) team[u.id] = std::max(team[u.id], u.support);
    }
  };
  outbox.addComponents(frame(1, 50));
  for (const GaussianComponent& c : frame(1, 50)) truth[c.id] = c.support;
  release(0.0);
  ThresholdRun run;
  for (int step = 1; step <= 300; ++step) {  // 30 s at 10 Hz: every support rises by 2 per frame
    const double t = 0.1 * step;
    outbox.addComponents({});  // a frame that made no component
    for (auto& [id, value] : truth) {
      value += 2.0F;
      outbox.setOwnSupport(id, value);
    }
    release(t);
    for (const auto& [id, value] : truth)
      run.worst_lag = std::max(run.worst_lag, static_cast<double>(value - team[id]) / static_cast<double>(value));
    EXPECT_LE(run.worst_lag, threshold / (1.0 + threshold) + kTolerance) << "at t = " << t;
  }
  for (int step = 1; step <= 25; ++step) release(30.0 + 0.1 * step);  // quiet for 2.5 s: one flush
  run.exact = outbox.empty() && std::all_of(truth.begin(), truth.end(), [&](const auto& kv) { return team[kv.first] == kv.second; });
  run.supports_sent = outbox.sent().supports;
  run.support_bytes = outbox.sent().support_bytes;
  return run;
}

TEST(MapOutbox, SupportThresholdCutsUpdatesAndStillConvergesExactly) {
  const ThresholdRun every = runThreshold(0.0);
  const ThresholdRun held = runThreshold(0.25);
  EXPECT_TRUE(every.exact);
  EXPECT_TRUE(held.exact) << "after a quiet flush period every support is the exact newest value";
  EXPECT_EQ(every.supports_sent, 50U * 300U) << "threshold 0: every change is sent";
  EXPECT_LT(held.supports_sent * 5, every.supports_sent) << "supports 160 -> 760: about 7 sends + flushes each";
  EXPECT_LT(held.support_bytes * 5, every.support_bytes);
  RecordProperty("supports_sent_every_change", std::to_string(every.supports_sent));
  RecordProperty("supports_sent_threshold_0_25", std::to_string(held.supports_sent));
}

TEST(MapOutbox, HeldSupportsKeepTheOutboxBusyUntilFlushed) {
  MapOutbox::Config config = perFrame();
  config.support_flush_period_s = 2.0;
  MapOutbox outbox(config, 0.0);
  outbox.addComponents(frame(1, 1));
  ASSERT_TRUE(outbox.next(0.0));
  const ComponentId id = ComponentId::make(1, 1, 1);
  outbox.setOwnSupport(id, 170.0F);  // +6 %: held
  EXPECT_EQ(outbox.heldSupports(), 1U);
  EXPECT_FALSE(outbox.empty()) << "a held value still waits (drain and digest snapshots wait for it)";
  EXPECT_GT(outbox.pendingBytes(), 0U);
  EXPECT_FALSE(outbox.next(1.0)) << "nothing is released before the flush period";
  outbox.setOwnSupport(id, 175.0F);
  const auto flushed = outbox.next(2.0);
  ASSERT_TRUE(flushed);
  ASSERT_EQ(flushed->supports.size(), 1U);
  EXPECT_EQ(flushed->supports[0].support, 175.0F) << "the newest held value";
  EXPECT_TRUE(outbox.empty());
  outbox.setOwnSupport(id, 400.0F);  // +129 %: at once
  const auto urgent = outbox.next(2.1);
  ASSERT_TRUE(urgent);
  EXPECT_EQ(urgent->supports[0].support, 400.0F);
}

}  // namespace
}  // namespace murmur::sharing

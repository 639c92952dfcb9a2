#include <gtest/gtest.h>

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

TEST(MapOutbox, UnlimitedLinkReleasesEverythingAtOnce) {
  MapOutbox outbox(MapOutbox::Config{}, 0.0);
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
      sent_bytes += config.overhead_bytes_per_delta + MapOutbox::kComponentBytes * delta->added.size() +
                    MapOutbox::kSupportBytes * delta->supports.size();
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

}  // namespace
}  // namespace murmur::sharing

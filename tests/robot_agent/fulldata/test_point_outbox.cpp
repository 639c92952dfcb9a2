// PointOutbox: unlimited links release everything; a limited link releases at its share.
#include <gtest/gtest.h>

#include "robot_agent/fulldata/point_outbox.h"

namespace murmur::fulldata {
namespace {

PointBatch batchOf(std::size_t points, std::uint32_t seq) {
  PointBatch b;
  b.seq = seq;
  b.hits_W.assign(points, Eigen::Vector3f::Zero());
  return b;
}

TEST(PointOutbox, UnlimitedLinkReleasesEverythingInOrder) {
  PointOutbox box({}, 0.0);
  for (std::uint32_t i = 1; i <= 5; ++i) box.push(batchOf(100, i));
  for (std::uint32_t i = 1; i <= 5; ++i) {
    std::optional<PointBatch> b = box.next(0.0);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->seq, i);
  }
  EXPECT_TRUE(box.empty());
  EXPECT_EQ(box.pendingBytes(), 0U);
}

// Released bytes over a window may exceed rate * window by at most the bucket and one batch.
TEST(PointOutbox, LimitedLinkReleasesAtItsShare) {
  PointOutbox::Config config;  // 80 % share, 0.5 s bucket
  const double link = 10000.0;
  PointOutbox box(config, link);
  for (std::uint32_t i = 1; i <= 200; ++i) box.push(batchOf(100, i));  // 1244 B each
  const std::size_t batch_bytes = batchOf(100, 0).payloadBytes();
  std::size_t released = 0;
  for (int step = 0; step <= 1000; ++step) {  // 10 s in 10 ms steps
    while (std::optional<PointBatch> b = box.next(0.01 * step)) released += b->payloadBytes();
  }
  const double expected = 0.8 * link * 10.0;
  EXPECT_LE(static_cast<double>(released), expected + 0.8 * link * config.burst_s + static_cast<double>(batch_bytes));
  EXPECT_GE(static_cast<double>(released), expected - static_cast<double>(batch_bytes));
}

TEST(PointOutbox, DropsTheOldestBeyondItsBound) {
  PointOutbox::Config config;
  config.max_queued = 3;
  PointOutbox box(config, 0.0);
  for (std::uint32_t i = 1; i <= 5; ++i) box.push(batchOf(1, i));
  EXPECT_EQ(box.dropped(), 2U);
  EXPECT_EQ(box.next(0.0)->seq, 3U);
}

}  // namespace
}  // namespace murmur::fulldata

// IngestLimiter (robot_agent/sharing/ingest_limiter.h) driven by a fake clock: the token-bucket
// property checked brute-force over every window, conformance of a sender within its rate,
// isolation between senders, size and sender-count limits.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "robot_agent/sharing/ingest_limiter.h"

namespace murmur::sharing {
namespace {

/// Slack for floating-point sums of rates and times, bytes.
constexpr double kByteTolerance = 1e-6;

SenderKey sender(std::uint8_t id) {
  SenderKey key{};
  key[0] = id;
  key[11] = static_cast<std::uint8_t>(0xA0 + id);
  return key;
}

struct Event {
  double t_s;
  std::uint32_t bytes;
  bool accepted;
};

IngestLimiter::Config smallConfig() {
  IngestLimiter::Config config;
  config.bytes_per_s = 10'000.0;
  config.burst_bytes = 30'000.0;
  config.max_sample_bytes = 8'000;
  config.max_senders = 4;
  return config;
}

TEST(IngestLimiter, DefaultConfigIsValid) {
  config::Issues issues;
  IngestLimiter::Config{}.validate(issues);
  EXPECT_TRUE(issues.empty());
  IngestLimiter::Config bad;
  bad.bytes_per_s = 0.0;
  bad.burst_bytes = 10.0;
  bad.max_senders = 0;
  config::Issues bad_issues;
  bad.validate(bad_issues);
  EXPECT_EQ(bad_issues.all().size(), 3U);
}

TEST(IngestLimiter, FrozenClockAdmitsExactlyTheBurst) {
  IngestLimiter limiter(smallConfig());
  int accepted = 0;
  for (int i = 0; i < 100; ++i) accepted += limiter.admit(sender(1), 1'000, 5.0) == IngestVerdict::kAccepted;
  EXPECT_EQ(accepted, 30);  // burst 30 kB / 1 kB
  const IngestCounts counts = limiter.counts().at(sender(1));
  EXPECT_EQ(counts.accepted_bytes, 30'000U);
  EXPECT_EQ(counts.over_rate_samples, 70U);
  EXPECT_EQ(counts.over_rate_bytes, 70'000U);
  // One second later the bucket holds one second of rate.
  accepted = 0;
  for (int i = 0; i < 100; ++i) accepted += limiter.admit(sender(1), 1'000, 6.0) == IngestVerdict::kAccepted;
  EXPECT_EQ(accepted, 10);
}

TEST(IngestLimiter, AcceptedBytesInEveryWindowStayWithinBurstPlusRate) {
  const IngestLimiter::Config config = smallConfig();
  IngestLimiter limiter(config);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::uint32_t> size(100, 6'000);
  std::exponential_distribution<double> gap(20.0);  // about 20 samples/s of ~3 kB: 6x the rate
  std::vector<Event> events;
  double t = 0.0;
  for (int i = 0; i < 1500; ++i) {
    t += gap(rng);
    const std::uint32_t bytes = size(rng);
    events.push_back({t, bytes, limiter.admit(sender(1), bytes, t) == IngestVerdict::kAccepted});
  }
  // Oracle: for every pair of events, what was accepted between them (inclusive) fits in a
  // full bucket plus the rate over the window.
  for (std::size_t a = 0; a < events.size(); ++a) {
    double sum = 0.0;
    for (std::size_t b = a; b < events.size(); ++b) {
      if (events[b].accepted) sum += events[b].bytes;
      ASSERT_LE(sum, config.burst_bytes + config.bytes_per_s * (events[b].t_s - events[a].t_s) + kByteTolerance)
          << "window " << a << ".." << b;
    }
  }
  // The bucket does not starve a flooder entirely: over the run it gets about the rate.
  const IngestCounts counts = limiter.counts().at(sender(1));
  EXPECT_GT(static_cast<double>(counts.accepted_bytes), 0.8 * config.bytes_per_s * t);
  EXPECT_GT(counts.over_rate_samples, 0U);
  EXPECT_EQ(counts.accepted_samples + counts.over_rate_samples, events.size());
}

TEST(IngestLimiter, ASenderWithinItsRateIsNeverDropped) {
  IngestLimiter limiter(smallConfig());
  for (int i = 0; i < 1000; ++i)  // 5 kB/s in 500 B samples, half the rate
    ASSERT_EQ(limiter.admit(sender(2), 500, 0.1 * i), IngestVerdict::kAccepted) << i;
}

TEST(IngestLimiter, AFlooderDoesNotStarveAnotherSender) {
  IngestLimiter limiter(smallConfig());
  int normal_dropped = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.01 * i;
    for (int k = 0; k < 10; ++k) limiter.admit(sender(1), 5'000, t);  // 5 MB/s
    if (i % 10 == 0) normal_dropped += limiter.admit(sender(2), 500, t) != IngestVerdict::kAccepted;  // 5 kB/s, half the rate
  }
  EXPECT_EQ(normal_dropped, 0);
  EXPECT_GT(limiter.counts().at(sender(1)).over_rate_samples, 9000U);
}

TEST(IngestLimiter, OversizedSamplesAndExtraSendersAreDroppedAndCounted) {
  IngestLimiter limiter(smallConfig());
  EXPECT_EQ(limiter.admit(sender(1), 8'001, 0.0), IngestVerdict::kTooLarge);
  EXPECT_EQ(limiter.counts().at(sender(1)).too_large_samples, 1U);
  EXPECT_EQ(limiter.admit(sender(1), 8'000, 0.0), IngestVerdict::kAccepted) << "an oversized sample costs no budget";
  for (std::uint8_t id = 2; id <= 4; ++id) EXPECT_EQ(limiter.admit(sender(id), 10, 0.0), IngestVerdict::kAccepted);
  EXPECT_EQ(limiter.admit(sender(5), 10, 0.0), IngestVerdict::kTooManySenders);
  EXPECT_EQ(limiter.untrackedDropped(), 1U);
  EXPECT_EQ(limiter.counts().size(), 4U) << "the sender table stays bounded";
  EXPECT_EQ(limiter.admit(sender(4), 10, 0.0, 9), IngestVerdict::kAccepted);
  EXPECT_EQ(limiter.counts().at(sender(4)).claimed_robot, 9U);
}

TEST(IngestLimiter, ClockGoingBackwardsGrantsNothing) {
  IngestLimiter limiter(smallConfig());
  for (int i = 0; i < 30; ++i) ASSERT_EQ(limiter.admit(sender(1), 1'000, 10.0), IngestVerdict::kAccepted);
  EXPECT_EQ(limiter.admit(sender(1), 1'000, 2.0), IngestVerdict::kOverRate);
  // Binary fractions of a second keep the token sums exact.
  EXPECT_EQ(limiter.admit(sender(1), 1'000, 10.0625), IngestVerdict::kOverRate) << "only 625 B accrued since t = 10 s, not since 2 s";
  EXPECT_EQ(limiter.admit(sender(1), 1'000, 10.125), IngestVerdict::kAccepted);
}

}  // namespace
}  // namespace murmur::sharing

// PointBus: a batch crosses the TEAM domain between two robots' buses unchanged; own
// samples are not returned.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "robot_agent/dds/point_bus.h"
#include "tests/support/test_domain.h"

namespace murmur::robot_agent {
namespace {

TEST(PointBus, ABatchCrossesTheTeamDomainUnchanged) {
  testing::TestDomains domains;
  dds::DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();
  dds::DdsNode sender_team(dds::Domain::kTeam, config, "robot_1");
  dds::DdsNode receiver_team(dds::Domain::kTeam, config, "robot_2");
  PointBus sender(sender_team, 1);
  PointBus receiver(receiver_team, 2);
  fulldata::PointBatch batch;
  batch.robot = 1;
  batch.incarnation = 2;
  batch.seq = 7;
  batch.stamp_ns = 123456789;
  batch.origin_W = Eigen::Vector3f(1.0F, 2.0F, 3.0F);
  for (int i = 0; i < 3000; ++i) batch.hits_W.emplace_back(0.001F * static_cast<float>(i), 1.0F, 2.0F);
  batch.misses_W = {Eigen::Vector3f(9.0F, 8.0F, 7.0F)};
  // Volatile durability: a sample written before discovery matched is not delivered, so
  // publish every half second until one arrives.
  std::vector<fulldata::PointBatch> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  auto next_publish = std::chrono::steady_clock::now();
  while (got.empty() && std::chrono::steady_clock::now() < deadline) {
    if (std::chrono::steady_clock::now() >= next_publish) {
      EXPECT_TRUE(sender.publish(batch));
      next_publish += std::chrono::milliseconds(500);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (fulldata::PointBatch& b : receiver.drain()) got.push_back(std::move(b));
  }
  ASSERT_FALSE(got.empty());
  const fulldata::PointBatch& b = got.front();
  EXPECT_EQ(b.robot, 1);
  EXPECT_EQ(b.incarnation, 2);
  EXPECT_EQ(b.seq, 7U);
  EXPECT_EQ(b.stamp_ns, 123456789U);
  EXPECT_EQ(b.origin_W, batch.origin_W);
  EXPECT_EQ(b.hits_W, batch.hits_W);
  EXPECT_EQ(b.misses_W, batch.misses_W);
  EXPECT_GE(sender.stats().payload_bytes, batch.payloadBytes());
  EXPECT_TRUE(sender.drain().empty());  // its own sample is skipped
}

TEST(PointBus, EncodeDecodeRoundTrips) {
  fulldata::PointBatch batch;
  batch.robot = 3;
  batch.seq = 1;
  batch.hits_W = {Eigen::Vector3f(1, 2, 3)};
  const fulldata::PointBatch back = PointBus::decode(PointBus::encode(batch));
  EXPECT_EQ(back.robot, 3);
  EXPECT_EQ(back.hits_W, batch.hits_W);
  EXPECT_TRUE(back.misses_W.empty());
}

}  // namespace
}  // namespace murmur::robot_agent

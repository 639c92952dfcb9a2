#include <gtest/gtest.h>

#include <thread>

#include "common/util/bounded_queue.h"

namespace murmur::util {
namespace {

TEST(BoundedQueue, DropsOldestWhenFullAndCounts) {
  BoundedQueue<int> q(3);
  for (int i = 1; i <= 5; ++i) q.push(i);
  EXPECT_EQ(q.dropped(), 2U);
  EXPECT_EQ(q.drain(), (std::vector<int>{3, 4, 5}));
}

TEST(BoundedQueue, DropNewestKeepsTheFirstItems) {
  BoundedQueue<int> q(2, OverflowPolicy::kDropNewest);
  EXPECT_TRUE(q.push(1));
  EXPECT_TRUE(q.push(2));
  EXPECT_FALSE(q.push(3));
  EXPECT_EQ(q.drain(), (std::vector<int>{1, 2}));
}

TEST(BoundedQueue, ConsumerReceivesEverythingInOrderAcrossThreads) {
  BoundedQueue<int> q(100000);
  std::thread producer([&] {
    for (int i = 0; i < 10000; ++i) q.push(i);
  });
  int expected = 0;
  while (expected < 10000) {
    if (auto v = q.popFor(std::chrono::milliseconds(100))) {
      ASSERT_EQ(*v, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(q.dropped(), 0U);
}

TEST(BoundedQueue, CloseWakesAWaitingConsumer) {
  BoundedQueue<int> q(4);
  std::thread closer([&] { q.close(); });
  EXPECT_FALSE(q.popFor(std::chrono::seconds(30)).has_value());
  closer.join();
}

}  // namespace
}  // namespace murmur::util

#include <cstdint>
#include <set>

#include <gtest/gtest.h>

#include "common/geometry/splitmix64.h"

namespace murmur::geometry {
namespace {

// The first outputs of splitmix64 seeded with 0 (Vigna's reference implementation, splitmix64.c).
TEST(SplitMix64, MatchesTheReferenceSequence) {
  SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(rng.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(rng.next(), 0x06c45d188009454fULL);
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(state, kGoldenGamma);
  EXPECT_EQ(mix64(kGoldenGamma), 0xe220a8397b1dcdafULL);
}

TEST(SplitMix64, UniformDrawsStayInRangeAndDependOnlyOnTheSeed) {
  SplitMix64 a(42);
  SplitMix64 b(42);
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform(-2.0, 3.0);
    EXPECT_GE(u, -2.0);
    EXPECT_LT(u, 3.0);
    EXPECT_EQ(u, b.uniform(-2.0, 3.0));
    EXPECT_LT(a.below(7), 7U);
    b.below(7);
  }
}

TEST(SplitMix64, HashCombineDependsOnOrder) {
  EXPECT_NE(hashCombine(hashCombine(0, 1), 2), hashCombine(hashCombine(0, 2), 1));
  std::set<std::uint64_t> seen;
  for (std::uint64_t v = 0; v < 1000; ++v) seen.insert(hashCombine(17, v));
  EXPECT_EQ(seen.size(), 1000U);
}

}  // namespace
}  // namespace murmur::geometry

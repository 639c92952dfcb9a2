#include <gtest/gtest.h>

#include "monitor/evaluation/box_clip.h"

namespace murmur::monitor {
namespace {

constexpr double kTol = 1e-12;
const Eigen::AlignedBox3d kBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 2));

TEST(ClipSegmentToBox, InsideSegmentIsWhole) {
  const auto span = clipSegmentToBox({0.5, 0.5, 0.5}, {1.5, 1.0, 1.8}, kBox);
  ASSERT_TRUE(span);
  EXPECT_NEAR(span->first, 0.0, kTol);
  EXPECT_NEAR(span->second, 1.0, kTol);
}

TEST(ClipSegmentToBox, CrossingSegmentIsCutAtBothFaces) {
  // x from -1 to 3 at y = z = 1: inside for x in [0, 2], i.e. t in [0.25, 0.75].
  const auto span = clipSegmentToBox({-1, 1, 1}, {3, 1, 1}, kBox);
  ASSERT_TRUE(span);
  EXPECT_NEAR(span->first, 0.25, kTol);
  EXPECT_NEAR(span->second, 0.75, kTol);
}

TEST(ClipSegmentToBox, MissingSegmentsGiveNothing) {
  EXPECT_FALSE(clipSegmentToBox({-1, 3, 1}, {3, 3, 1}, kBox));   // parallel, above the box
  EXPECT_FALSE(clipSegmentToBox({3, 3, 3}, {5, 4, 3}, kBox));    // pointing away
  EXPECT_FALSE(clipSegmentToBox({-2, 1, 1}, {-0.5, 1, 1}, kBox));  // stops short
}

}  // namespace
}  // namespace murmur::monitor

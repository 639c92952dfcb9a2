// FullDataMapper: a teammate's shared points rebuild the sender's map; novelty suppresses
// re-sending what is known; malformed batches are refused and counted, changing nothing.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/fulldata/full_data_mapper.h"

namespace murmur::fulldata {
namespace {

// A 40x30 camera looking along +x of W from `position`, seeing a wall `depth_m` ahead; the
// top rows see nothing (no return).
struct WallView {
  std::vector<std::uint16_t> depth_mm;
  sensor::DepthImage view;

  WallView(const Eigen::Vector3d& position, double depth_m) {
    view.camera = sensor::PinholeCamera{40, 30, 20.0, 20.0, 20.0, 15.0, 6.0};
    depth_mm.assign(40 * 30, static_cast<std::uint16_t>(std::lround(depth_m * 1000.0)));
    for (int i = 0; i < 40 * 4; ++i) depth_mm[static_cast<std::size_t>(i)] = 0;
    view.depth_mm = depth_mm;
    Eigen::Matrix3d R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z along W x, x right (-y), y down (-z)
    view.T_W_C.linear() = R;
    view.T_W_C.translation() = position;
  }
};

mapping::OccupancyGrid::Config gridConfig() {
  mapping::OccupancyGrid::Config c;
  c.size_x_cells = 120;
  c.size_y_cells = 120;
  c.size_z_cells = 48;
  return c;
}

FullDataMapper makeMapper(std::uint16_t robot, int max_points_per_batch) {
  FullDataMapper::Config config;
  config.max_points_per_batch = max_points_per_batch;
  return FullDataMapper(config, {}, gridConfig(), {}, robot, 1, 3, 0.0);
}

long long differingCells(const GlobalOccupancyGrid& a, const GlobalOccupancyGrid& b, const geometry::CellBox& box) {
  std::vector<std::int16_t> ca;
  std::vector<std::int16_t> cb;
  a.copyBox(box, ca);
  b.copyBox(box, cb);
  long long n = 0;
  for (std::size_t i = 0; i < ca.size(); ++i) n += ca[i] != cb[i];
  return n;
}

TEST(FullDataMapper, ATeammatesPointsRebuildTheSendersFirstFrame) {
  FullDataMapper sender = makeMapper(1, 1 << 16);  // one batch per frame: the same hits-first set
  FullDataMapper receiver = makeMapper(2, 1 << 16);
  const Eigen::Vector3d p(1.0, 2.0, 1.5);
  const WallView wall(p, 3.0);
  const FullDataFrameStats stats = sender.onFrame(wall.view, p, 1000);
  ASSERT_TRUE(stats.ok);
  EXPECT_EQ(stats.points_in, 1200U);
  EXPECT_EQ(stats.novel_hits + stats.novel_misses, 1200U);  // all new in an empty map
  EXPECT_EQ(stats.novel_misses, 160U);
  EXPECT_EQ(stats.batches, 1U);
  std::optional<PointBatch> batch = sender.nextOutgoing(0.0);
  ASSERT_TRUE(batch);
  EXPECT_FALSE(sender.nextOutgoing(0.0));
  EXPECT_EQ(batch->robot, 1);
  EXPECT_EQ(batch->seq, 1U);
  EXPECT_EQ(sender.totals().novel_points_bytes, batch->payloadBytes());
  EXPECT_EQ(receiver.onRemote(*batch), std::nullopt);
  EXPECT_EQ(receiver.totals().remote_points, 1200U);
  EXPECT_EQ(receiver.remotePointsBySender().at(1), 1200U);
  const geometry::CellBox region{Eigen::Vector3i(-20, -50, -20), Eigen::Vector3i(90, 90, 60)};
  EXPECT_GT(sender.globalGrid().observedCellCount(), 5000);
  EXPECT_EQ(differingCells(sender.globalGrid(), receiver.globalGrid(), region), 0);
  EXPECT_EQ(receiver.globalGrid().observedCellCount(), sender.globalGrid().observedCellCount());
}

TEST(FullDataMapper, KnownPointsAreNotSentAgainAndTheCutFollowsTheTeam) {
  FullDataMapper a = makeMapper(1, 500);
  FullDataMapper b = makeMapper(2, 500);
  const Eigen::Vector3d p(0.0, 0.0, 1.5);
  const WallView wall(p, 3.0);
  // The same view until its cells clamp (OctoMap's 0.7/0.4 updates need several looks);
  // every novel batch goes to b.
  std::size_t batches = 0;
  std::size_t first_frame_batches = 0;
  for (int look = 0; look < 7; ++look) {
    a.onFrame(wall.view, p, static_cast<std::uint64_t>(look));
    while (std::optional<PointBatch> batch = a.nextOutgoing(0.0)) {
      EXPECT_LE(batch->size(), 500U);
      EXPECT_EQ(b.onRemote(*batch), std::nullopt);
      ++batches;
    }
    if (look == 0) first_frame_batches = batches;
  }
  EXPECT_EQ(first_frame_batches, 3U);  // 1200 points in batches of 500
  EXPECT_LT(a.totals().points_novel, 7U * 1200U);  // the later looks carry less
  // b now sees the same wall: its cut already holds a's points, so little is novel.
  const FullDataFrameStats again = b.onFrame(wall.view, p, 2);
  EXPECT_LT(again.novel_hits + again.novel_misses, 1200U / 10);
  // b's local grid (the planner's) knows the wall cell a saw.
  const Eigen::Vector3i wall_cell = b.localGrid().cellOf(Eigen::Vector3f(3.0F, 0.0F, 1.5F));
  EXPECT_GT(b.localGrid().rawLogOdds(wall_cell), 0);
  EXPECT_EQ(b.totals().unreachable_cells, 0U);
}

TEST(FullDataMapper, MalformedBatchesAreRefusedAndCounted) {
  FullDataMapper m = makeMapper(2, 4096);
  PointBatch good;
  good.robot = 1;
  good.origin_W = Eigen::Vector3f(0, 0, 1);
  good.hits_W = {Eigen::Vector3f(2, 0, 1)};
  const auto with = [&](auto change) {
    PointBatch b = good;
    change(b);
    return b;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(m.onRemote(with([](PointBatch& b) { b.robot = 0; })), PointReject::kBadSender);
  EXPECT_EQ(m.onRemote(with([](PointBatch& b) { b.robot = 2; })), PointReject::kBadSender);  // own id
  EXPECT_EQ(m.onRemote(with([](PointBatch& b) { b.robot = 4; })), PointReject::kBadSender);  // team of 3
  EXPECT_EQ(m.onRemote(with([&](PointBatch& b) { b.misses_W = {Eigen::Vector3f(nan, 0, 0)}; })), PointReject::kNonFinite);
  EXPECT_EQ(m.onRemote(with([&](PointBatch& b) { b.origin_W.x() = nan; })), PointReject::kNonFinite);
  EXPECT_EQ(m.onRemote(with([](PointBatch& b) { b.origin_W.x() = 1e4F; })), PointReject::kOutOfBounds);
  EXPECT_EQ(m.onRemote(with([](PointBatch& b) { b.hits_W[0].x() = 80.0F; })), PointReject::kTooLong);
  EXPECT_EQ(m.onRemote(with([](PointBatch& b) { b.hits_W.assign(70000, Eigen::Vector3f(1, 0, 1)); })),
            PointReject::kTooLarge);
  EXPECT_EQ(m.totals().rejected, 8U);
  EXPECT_EQ(m.rejects()[static_cast<std::size_t>(PointReject::kBadSender)], 3U);
  EXPECT_EQ(m.globalGrid().observedCellCount(), 0);
  EXPECT_EQ(m.onRemote(good), std::nullopt);
  EXPECT_EQ(m.globalGrid().observedCellCount(), 21);  // 20 free cells and the hit
}

TEST(FullDataMapper, ConfigValidation) {
  FullDataMapper::Config c;
  config::Issues ok;
  c.validate(ok);
  EXPECT_TRUE(ok.empty());
  c.max_points_per_batch = 0;
  c.global.bounds_max_m.x() = -600.0;
  config::Issues bad;
  c.validate(bad);
  ASSERT_EQ(bad.all().size(), 2U);
  EXPECT_EQ(bad.all()[0].key, "global.bounds_max_m");
  EXPECT_EQ(bad.all()[1].key, "max_points_per_batch");
}

}  // namespace
}  // namespace murmur::fulldata

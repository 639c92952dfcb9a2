// Closed loop on a synthetic room: plan, execute the first action, reveal the true room along
// it with the camera, replan. Exploration must progress and no plan may be unsafe.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_agent/planning/exploration_planner.h"

namespace murmur::planning {
namespace {

constexpr float kFree = 0.1F;
constexpr float kOccupied = 0.98F;
constexpr int kReplans = 12;
constexpr double kMinEntropyDrop = 0.25;  // of the entropy left after the first look

// 8 m x 8 m x 3 m room at 0.1 m with walls, floor, ceiling and a 1 m pillar: true occupancy.
std::vector<std::uint8_t> trueRoom(const GridSnapshot& g) {
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(g.size()), 0);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3i c = g.unlinear(i);
    const Eigen::Vector3d p = g.cellCenter_W(c);
    const bool wall = (c.array() <= 1).any() || (c.array() >= g.dims.array() - 2).any();
    const bool pillar = std::abs(p.x() - 5.0) < 0.5 && std::abs(p.y() - 5.0) < 0.5;
    occupied[static_cast<std::size_t>(i)] = wall || pillar ? 1 : 0;
  }
  return occupied;
}

// Marks what the camera at `pose` sees of the true room: free along each beam up to the first
// occupied cell, which becomes occupied (a perfect sensor; 0.05 m steps, 1200 beams).
void reveal(GridSnapshot& belief, const std::vector<std::uint8_t>& truth, const ViewPose& pose) {
  CameraModel::Config cc;
  cc.beam_stride_px = 8;
  const CameraModel camera(cc);
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  for (const Eigen::Vector3d& d_B : camera.directions_B()) {
    const Eigen::Vector3d d_W(c * d_B.x() - s * d_B.y(), s * d_B.x() + c * d_B.y(), d_B.z());
    for (double t = 0.0; t <= cc.max_range_m; t += 0.05) {
      const std::optional<std::int64_t> i = belief.indexOf(pose.position_W + t * d_W);
      if (!i) break;
      const auto k = static_cast<std::size_t>(*i);
      belief.occupancy[k] = truth[k] ? kOccupied : kFree;
      if (truth[k]) break;
    }
  }
}

double entropy(const GridSnapshot& g) {
  double h = 0.0;
  for (const float p : g.occupancy)
    if (p > 0.0F && p < 1.0F) h -= p * std::log(p) + (1.0F - p) * std::log(1.0F - p);
  return h;
}

TEST(ExplorationLoop, RevealingTheRoomAlongThePlansReducesEntropyWithoutAnUnsafePlan) {
  GridSnapshot belief = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {80, 80, 30}, 0.5F);
  const std::vector<std::uint8_t> truth = trueRoom(belief);
  const Eigen::Vector3d start_W(2.0, 2.0, 1.5);
  for (std::int64_t i = 0; i < belief.size(); ++i)  // the robot knows the space around itself
    if ((belief.cellCenter_W(belief.unlinear(i)) - start_W).norm() < 1.2)
      belief.occupancy[static_cast<std::size_t>(i)] = kFree;
  motion::FlatState state = restState(start_W, 0.0);
  reveal(belief, truth, {state.position_m, state.yaw_rad});

  ExplorationPlanner::Config config;
  config.mcts.iterations = 200;
  config.view_library.n_budget = 32;
  ExplorationPlanner planner(config);
  ViewLibrary library(config.view_library, 1, 0);
  const double h0 = entropy(belief);
  double h_prev = h0, now_s = 0.0;
  int planned = 0;
  for (int replan = 0; replan < kReplans; ++replan) {
    const PlanResult r = planner.plan(belief, library, {.start = state, .now_s = now_s, .seed = 100 + static_cast<std::uint64_t>(replan)});
    ASSERT_TRUE(r.status == PlannerStatus::kPlanned || r.status == PlannerStatus::kNothingToGain)
        << replan << " " << toString(r.status);
    planned += r.status == PlannerStatus::kPlanned ? 1 : 0;
    ASSERT_TRUE(planner.safeSet().isSafe(r.trajectory)) << replan;
    // Execute the first action, looking every 0.5 s; the robot never enters a true obstacle.
    for (double t = now_s + 0.5; t <= r.execute_until_s + 1e-9; t += 0.5) {
      const motion::FlatState x = *r.trajectory.evaluate(t);
      const std::optional<std::int64_t> cell = belief.indexOf(x.position_m);
      ASSERT_TRUE(cell);
      ASSERT_FALSE(truth[static_cast<std::size_t>(*cell)]) << replan;
      reveal(belief, truth, {x.position_m, x.yaw_rad});
    }
    state = *r.trajectory.evaluate(r.execute_until_s);
    now_s = r.execute_until_s;
    const double h = entropy(belief);
    EXPECT_LE(h, h_prev + 1e-6) << replan;  // revealing never adds uncertainty
    h_prev = h;
  }
  EXPECT_GE(planned, kReplans / 2);
  EXPECT_LT(h_prev, (1.0 - kMinEntropyDrop) * h0) << "h0 " << h0 << " final " << h_prev;
}

}  // namespace
}  // namespace murmur::planning

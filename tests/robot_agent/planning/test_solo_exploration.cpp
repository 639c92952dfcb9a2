// End to end, one robot: a small procedural room (10 x 10 x 3.2 m, two shelf rows, clutter),
// rendered, mapped and planned with the production cores in lockstep (deploy/solo_explore/solo_explorer).
// Ground truth: the simulator's collision count and the independent evaluation grid.
#include <gtest/gtest.h>

#include "deploy/solo_explore/solo_explorer.h"
#include "world_sim/scene/procedural_warehouse.h"

namespace murmur::solo {
namespace {

constexpr double kDurationS = 240.0;  // an upper bound: it stops when done (measured 129.0 s; 157.5 s before the climb-slope rule, 65 s with beam-by-beam MC tracing)
constexpr double kMinReducedFraction = 0.8;  // of the room box's entropy (measured 0.887 when done; the rest is inside solids)
constexpr double kMinPathM = 5.0;            // it flies (measured 18.8 m)
constexpr int kMaxNoSafePlan = 6;  // a search ahead from the plan's future state may find it unsafe on newer cells, and the own-evidence veto rejects first actions the camera has not confirmed (measured 1 to 4: the single trajectory varies with any change)

scene::ProceduralWarehouse::Config room() {
  scene::ProceduralWarehouse::Config c;
  c.size_m = {10.0, 10.0, 3.2};
  c.shelf_height_m = 2.0;
  c.shelf_levels = 2;
  c.row_segment_length_m = 4.0;
  c.clutter_count = 4;
  c.offices = false;
  c.mezzanine = false;
  c.office_height_m = 2.4;
  return c;
}

TEST(SoloExploration, OneRobotExploresASmallRoomUntilDoneWithoutCollision) {
  const scene::World world = scene::ProceduralWarehouse(room()).generate();
  SoloConfig config;
  config.duration_s = kDurationS;
  config.start_W = {3.61, 0.75, 1.0};  // world_sim's sampled launch site in this room (seed 7, 0.8 m clear)
  config.planning.geofence_min_m = {-5.0, -5.0, 0.0};
  config.planning.geofence_max_m = {5.0, 5.0, 3.2};
  const SoloResult result = runSolo(world, config);
  RecordProperty("end_s", std::to_string(result.end_s));

  EXPECT_TRUE(result.done) << "still exploring at t = " << result.end_s << " s";
  EXPECT_EQ(result.collisions, 0);
  EXPECT_GE(result.path_length_m, kMinPathM);
  ASSERT_FALSE(result.entropy_reduction_bits.empty());
  EXPECT_GE(result.entropy_reduction_bits.back().second / result.initial_entropy_bits, kMinReducedFraction);
  // Most of the room is seen early, not in a last-minute sweep: 90 % of the final reduction
  // within the first half of the run (the rest is the corners and behind the shelves).
  const double final_bits = result.entropy_reduction_bits.back().second;
  double t90 = result.end_s;
  for (const auto& [t, bits] : result.entropy_reduction_bits)
    if (bits >= 0.9 * final_bits) {
      t90 = t;
      break;
    }
  EXPECT_LE(t90, 0.5 * result.end_s);
  int no_safe_plan = 0;
  for (const SoloReplan& r : result.replans) no_safe_plan += r.status == "no_safe_plan";
  EXPECT_LE(no_safe_plan, kMaxNoSafePlan);
}

}  // namespace
}  // namespace murmur::solo

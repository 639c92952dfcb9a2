#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "tests/world_sim/scene/world_oracles.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/procedural_tunnels.h"

namespace murmur::scene {
namespace {

constexpr double kRobotRadiusM = 0.3;
constexpr double kFloodCellM = 0.2;
constexpr double kLengthStepM = 0.05;
constexpr double kSlopeTolDeg = 0.5;  // floors measured on the mesh, vertices within a few cm of the plan
constexpr double kContainTolM = 0.5;  // roughness plus a flood cell
constexpr double kFarM = 300.0;
constexpr double kVolumeFactor = 1.25;  // reachable volume with stopes over that of the closed mine

Eigen::Vector2d sideOf(const TunnelSegment& s) {
  const Eigen::Vector2d d = (s.end_W - s.start_W).head<2>().normalized();
  return {-d.y(), d.x()};
}

/// Floor centre at horizontal distance along_m from the segment's start.
Eigen::Vector3d floorPoint(const TunnelSegment& s, double along_m) {
  const Eigen::Vector2d d = (s.end_W - s.start_W).head<2>().normalized();
  const Eigen::Vector2d xy = s.start_W.head<2>() + along_m * d;
  return {xy.x(), xy.y(), s.floorZ(along_m)};
}

bool inChamber(const TunnelNetwork& net, const Eigen::Vector3d& p, double grow_m) {
  for (const TunnelChamber& ch : net.chambers) {
    const Eigen::AlignedBox3d b = ch.box();
    if (Eigen::AlignedBox3d(b.min().array() - grow_m, b.max().array() + grow_m).contains(p)) return true;
  }
  return false;
}

/// True if p lies in the stope's planned box (over the opening, up to its cap) grown by tol_m.
bool inStope(const TunnelNetwork& net, const TunnelStope& st, const Eigen::Vector3d& p, double tol_m) {
  const TunnelSegment& s = net.segments[static_cast<std::size_t>(st.segment)];
  const Eigen::Vector2d d = (s.end_W - s.start_W).head<2>().normalized();
  const double along = (p.head<2>() - s.start_W.head<2>()).dot(d), u = (p.head<2>() - s.start_W.head<2>()).dot(sideOf(s));
  return along >= st.from_m - tol_m && along <= st.to_m + tol_m && std::abs(u) <= 0.5 * s.width_m + tol_m &&
         p.z() >= s.floorZ(std::clamp(along, 0.0, s.horizontalLengthM())) - tol_m && p.z() <= st.cap_z_m + tol_m;
}

/// True if p lies in the planned air (segments, shafts, chambers, stopes) grown by tol_m.
bool inPlannedAir(const TunnelNetwork& net, const Eigen::Vector3d& p, double tol_m) {
  if (inChamber(net, p, tol_m)) return true;
  for (const TunnelStope& st : net.stopes)
    if (inStope(net, st, p, tol_m)) return true;
  for (const TunnelNode& n : net.nodes) {
    const double v = p.z() - n.floor_W.z();
    if ((p - n.floor_W).head<2>().norm() <= n.radius_m + tol_m && v >= -tol_m && v <= n.height_m + tol_m) return true;
  }
  for (const TunnelSegment& s : net.segments) {
    const Eigen::Vector2d d = (s.end_W - s.start_W).head<2>().normalized();
    const double along = (p.head<2>() - s.start_W.head<2>()).dot(d), u = (p.head<2>() - s.start_W.head<2>()).dot(sideOf(s));
    const double v = p.z() - s.floorZ(std::clamp(along, 0.0, s.horizontalLengthM()));
    if (along >= -tol_m && along <= s.horizontalLengthM() + tol_m && std::abs(u) <= 0.5 * s.width_m + tol_m && v >= -tol_m &&
        v <= s.height_m + tol_m)
      return true;
  }
  return false;
}

TEST(ProceduralTunnels, DefaultConfigIsValid) {
  murmur::config::Issues issues;
  ProceduralTunnels::Config().validate(issues);
  EXPECT_TRUE(issues.empty()) << issues.all().front().key << " " << issues.all().front().reason;
}

TEST(ProceduralTunnels, BadValuesNameTheirKeys) {
  ProceduralTunnels::Config c;
  c.max_slope_deg = 45.0;
  c.chamber_size_max_m = {30.0, 30.0, 5.0};
  murmur::config::Issues issues;
  c.validate(issues);
  std::vector<std::string> keys;
  for (const auto& issue : issues.all()) keys.push_back(issue.key);
  EXPECT_NE(std::find(keys.begin(), keys.end(), "max_slope_deg"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "chamber_size_max_m"), keys.end());
}

TEST(ProceduralTunnels, SameSeedGivesIdenticalTrianglesAndOtherSeedsDiffer) {
  const World a = ProceduralTunnels().generate();
  EXPECT_TRUE(testing::sameTriangles(a.mesh, ProceduralTunnels().generate().mesh));
  ProceduralTunnels::Config c;
  c.seed = 2;
  EXPECT_FALSE(testing::sameTriangles(a.mesh, ProceduralTunnels(c).generate().mesh));
}

TEST(ProceduralTunnels, DefaultMineHasAKilometreOfTunnelsWithJunctionsLoopsDeadEndsAndChambers) {
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL, 4ULL}) {
    ProceduralTunnels::Config c;
    c.seed = seed;
    const TunnelNetwork net = ProceduralTunnels(c).network();
    // Centreline outside the chambers, ramps included.
    double length = 0.0;
    for (const TunnelSegment& s : net.segments) {
      for (double a = 0.0; a < s.horizontalLengthM(); a += kLengthStepM) {
        const Eigen::Vector3d p = floorPoint(s, a), q = floorPoint(s, std::min(a + kLengthStepM, s.horizontalLengthM()));
        if (!inChamber(net, p, 0.0)) length += (q - p).norm();
      }
    }
    EXPECT_GE(length, 1000.0) << "seed " << seed;
    std::map<int, int> degree;
    int dead_ends = 0, open = 0;
    for (const TunnelSegment& s : net.segments) {
      ++degree[s.from];
      ++degree[s.to];
      open += s.open_ceiling ? 1 : 0;
    }
    for (const auto& [node, d] : degree) dead_ends += d == 1 ? 1 : 0;
    const int junctions = static_cast<int>(std::count_if(degree.begin(), degree.end(), [](const auto& e) { return e.second >= 3; }));
    EXPECT_GE(junctions, 10) << "seed " << seed;
    EXPECT_GE(dead_ends, 3) << "seed " << seed;
    // Independent cycles of a connected graph: edges - nodes + 1.
    EXPECT_GE(static_cast<int>(net.segments.size()) - static_cast<int>(degree.size()) + 1, 5) << "seed " << seed;
    EXPECT_EQ(net.chambers.size(), 3U) << "seed " << seed;
    EXPECT_NEAR(open, c.open_ceiling_fraction * static_cast<double>(net.segments.size()), 1.0) << "seed " << seed;
    EXPECT_EQ(net.stopes.size(), static_cast<std::size_t>(open)) << "seed " << seed;
  }
}

// Width, height and slope measured on the triangles with rays, not read from the plan.
TEST(ProceduralTunnels, SectionsAndSlopesMeasuredOnTheMeshAreInBounds) {
  const ProceduralTunnels tunnels;
  const TunnelNetwork net = tunnels.network();
  const World world = tunnels.generate();
  const render::DepthRenderer rays(world.mesh, {});
  double steepest = 0.0;
  for (const TunnelSegment& s : net.segments) {
    const double mid = s.flat_start_m + 0.5 * (s.horizontalLengthM() - s.flat_start_m - s.flat_end_m);
    if (inChamber(net, floorPoint(s, mid), 0.5)) continue;
    const Eigen::Vector3d o = floorPoint(s, mid) + Eigen::Vector3d(0.0, 0.0, 1.2);
    const Eigen::Vector3d side(sideOf(s).x(), sideOf(s).y(), 0.0);
    const auto left = rays.castRay(o, side, kFarM), right = rays.castRay(o, -side, kFarM);
    const auto down = rays.castRay(o, -Eigen::Vector3d::UnitZ(), kFarM), up = rays.castRay(o, Eigen::Vector3d::UnitZ(), kFarM);
    ASSERT_TRUE(left && right && down) << "segment " << s.from << "-" << s.to;
    EXPECT_GE(*left + *right, 2.0);
    EXPECT_LE(*left + *right, 4.0);
    ASSERT_TRUE(up) << "segment " << s.from << "-" << s.to;  // a ceiling or a stope's cap
    EXPECT_EQ(*up + *down > render::CameraModel::Config{}.max_range_m, s.open_ceiling) << "segment " << s.from << "-" << s.to;
    if (!s.open_ceiling) {
      EXPECT_GE(*up + *down, 2.5);
      EXPECT_LE(*up + *down, 4.0);
    }
    // The ramp's floor, measured at both of its ends.
    const double ramp = s.horizontalLengthM() - s.flat_start_m - s.flat_end_m;
    if (ramp < 2.0) continue;
    const auto floorAt = [&](double a) {
      const Eigen::Vector3d top = floorPoint(s, a) + Eigen::Vector3d(0.0, 0.0, 1.0);
      const auto d = rays.castRay(top, -Eigen::Vector3d::UnitZ(), kFarM);
      EXPECT_TRUE(d);
      return top.z() - d.value_or(0.0);
    };
    const double rise = std::abs(floorAt(s.flat_start_m + ramp) - floorAt(s.flat_start_m));
    steepest = std::max(steepest, std::atan2(rise, ramp) * 180.0 / M_PI);
  }
  EXPECT_LE(steepest, 15.0 + kSlopeTolDeg);
  EXPECT_GE(steepest, 5.0);  // there are ramps
}

/// A random point of a segment's air within 30 % of its width of the axis, 0.3-2.2 m up: anywhere
/// along it, or (`between_nodes`) at least a width beyond the flats at its ends, away from shafts
/// and chambers (such segments have ramps of more than two widths).
Eigen::Vector3d pointIn(const TunnelSegment& s, geometry::SplitMix64& rng, bool between_nodes) {
  const Eigen::Vector3d side(sideOf(s).x(), sideOf(s).y(), 0.0);
  const double a = between_nodes ? rng.uniform(s.flat_start_m + s.width_m, s.horizontalLengthM() - s.flat_end_m - s.width_m)
                                 : rng.uniform(0.0, s.horizontalLengthM());
  return floorPoint(s, a) + rng.uniform(-0.3, 0.3) * s.width_m * side + Eigen::Vector3d(0.0, 0.0, rng.uniform(0.3, 2.2));
}

// Walls are whole, open ceilings included: a ray across the tunnel meets its wall.
TEST(ProceduralTunnels, HorizontalRaysAcrossATunnelHitItsWall) {
  const ProceduralTunnels tunnels;
  const TunnelNetwork net = tunnels.network();
  const World world = tunnels.generate();
  const render::DepthRenderer rays(world.mesh, {});
  std::vector<const TunnelSegment*> long_ones;
  for (const TunnelSegment& s : net.segments) {
    if (s.horizontalLengthM() - s.flat_start_m - s.flat_end_m > 2.0 * s.width_m) long_ones.push_back(&s);
  }
  ASSERT_GT(long_ones.size(), net.segments.size() / 2);
  geometry::SplitMix64 rng(5);
  for (int k = 0; k < 5000; ++k) {
    const TunnelSegment& s = *long_ones[rng.below(long_ones.size())];
    const Eigen::Vector3d p = pointIn(s, rng, true);
    const double a = std::atan2(sideOf(s).y(), sideOf(s).x()) + (rng.chance(0.5) ? 0.0 : M_PI) + rng.uniform(-1.0, 1.0) * M_PI / 6.0;
    const auto hit = rays.castRay(p, Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), kFarM);
    ASSERT_TRUE(hit) << p.transpose();
    EXPECT_LT(*hit, 2.0 * s.width_m) << p.transpose();
  }
}

// The skin is closed, stopes included: no ray from inside gets out, in any direction.
TEST(ProceduralTunnels, NoRayFromInsideGetsOut) {
  for (double open : {0.0, 0.2}) {
    ProceduralTunnels::Config c;
    c.open_ceiling_fraction = open;
    const ProceduralTunnels tunnels(c);
    const TunnelNetwork net = tunnels.network();
    const World world = tunnels.generate();
    const render::DepthRenderer rays(world.mesh, {});
    geometry::SplitMix64 rng(6);
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d p = pointIn(net.segments[rng.below(net.segments.size())], rng, false);
      ASSERT_TRUE(rays.castRay(p, testing::randomDirection(rng, k % 2 == 0), kFarM)) << "open " << open << " at " << p.transpose();
    }
  }
}

// Straight up from the floor under an opening the camera gets no return: the cap lies beyond its
// range (and the stope is closed above).
TEST(ProceduralTunnels, RaysStraightUpThroughAnOpeningGetNoReturnWithinTheCameraRange) {
  const double range_m = render::CameraModel::Config{}.max_range_m;
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL, 6ULL}) {
    ProceduralTunnels::Config c;
    c.seed = seed;
    const ProceduralTunnels tunnels(c);
    const TunnelNetwork net = tunnels.network();
    const World world = tunnels.generate();
    const render::DepthRenderer rays(world.mesh, {});
    int cast = 0;
    for (const TunnelStope& st : net.stopes) {
      const TunnelSegment& s = net.segments[static_cast<std::size_t>(st.segment)];
      const Eigen::Vector3d side(sideOf(s).x(), sideOf(s).y(), 0.0);
      for (double a = st.from_m + 1.0; a <= st.to_m - 1.0; a += 0.5) {
        for (double u : {-0.25 * s.width_m, 0.0, 0.25 * s.width_m}) {
          // From the floor as meshed: 1 cm above where a ray down from 1 m meets it.
          const Eigen::Vector3d above = floorPoint(s, a) + u * side + Eigen::Vector3d(0.0, 0.0, 1.0);
          const auto floor = rays.castRay(above, -Eigen::Vector3d::UnitZ(), kFarM);
          ASSERT_TRUE(floor) << above.transpose();
          const Eigen::Vector3d o = above - Eigen::Vector3d(0.0, 0.0, *floor - 0.01);
          EXPECT_FALSE(rays.castRay(o, Eigen::Vector3d::UnitZ(), range_m)) << "seed " << seed << " at " << o.transpose();
          const auto cap = rays.castRay(o, Eigen::Vector3d::UnitZ(), kFarM);
          ASSERT_TRUE(cap) << "seed " << seed << " at " << o.transpose();
          EXPECT_NEAR(o.z() + *cap, st.cap_z_m, 2.0 * c.roughness_m) << "seed " << seed << " at " << o.transpose();  // the cap
          ++cast;
        }
      }
    }
    EXPECT_GE(cast, 30) << "seed " << seed;
  }
}

/// Free cells (kFloodCellM) reached from the centre of the start region.
testing::FreeSpaceFlood floodFromStart(const World& world) {
  motion::CollisionChecker::Config cc;
  cc.radius_m = kRobotRadiusM;
  const motion::CollisionChecker checker(world.mesh, cc);
  EXPECT_TRUE(world.start_region_W.has_value());
  return testing::FreeSpaceFlood(checker, world.bounds_W, kFloodCellM, world.start_region_W->center());
}

TEST(ProceduralTunnels, FloodFromTheStartReachesEveryTunnelAndStopeAndStaysInThem) {
  const ProceduralTunnels tunnels;
  const TunnelNetwork net = tunnels.network();
  const testing::FreeSpaceFlood flood = floodFromStart(tunnels.generate());
  ASSERT_GT(flood.reached().size(), 100000U);
  std::size_t outside = 0;
  for (const Eigen::Vector3d& p : flood.reached()) outside += inPlannedAir(net, p, kContainTolM) ? 0 : 1;
  EXPECT_EQ(outside, 0U);
  for (const TunnelSegment& s : net.segments) {
    const Eigen::Vector3d mid = floorPoint(s, 0.5 * s.horizontalLengthM());
    bool found = false;
    for (double z = 0.4; z < s.height_m - 0.4 && !found; z += kFloodCellM) found = flood.reachedAt(mid + Eigen::Vector3d(0.0, 0.0, z));
    EXPECT_TRUE(found) << "segment " << s.from << "-" << s.to << " at " << mid.transpose();
  }
  // Each stope is entered: its middle is reached well above its tunnel's ceiling.
  for (const TunnelStope& st : net.stopes) {
    const TunnelSegment& s = net.segments[static_cast<std::size_t>(st.segment)];
    const Eigen::Vector3d mid = floorPoint(s, 0.5 * (st.from_m + st.to_m));
    EXPECT_TRUE(flood.reachedAt({mid.x(), mid.y(), st.cap_z_m - 1.0})) << "stope over " << s.from << "-" << s.to;
  }
}

// The stopes keep the flood in the mine: it grows by their air, not by the rock's.
TEST(ProceduralTunnels, StopesAddLittleToTheFreeVolume) {
  ProceduralTunnels::Config closed;
  closed.open_ceiling_fraction = 0.0;
  const double cell_m3 = std::pow(kFloodCellM, 3);
  const double closed_m3 = static_cast<double>(floodFromStart(ProceduralTunnels(closed).generate()).reached().size()) * cell_m3;
  const double open_m3 = static_cast<double>(floodFromStart(ProceduralTunnels().generate()).reached().size()) * cell_m3;
  ::testing::Test::RecordProperty("closed_m3", std::to_string(closed_m3));
  ::testing::Test::RecordProperty("with_stopes_m3", std::to_string(open_m3));
  EXPECT_GT(open_m3, closed_m3);
  EXPECT_LT(open_m3, kVolumeFactor * closed_m3) << "closed " << closed_m3 << " m3, with stopes " << open_m3 << " m3";
}

TEST(ProceduralTunnels, StartsAreSampledFreeInTheStartChamber) {
  const ProceduralTunnels tunnels;
  const TunnelNetwork net = tunnels.network();
  const World world = tunnels.generate();
  ASSERT_TRUE(world.start_region_W.has_value());
  const TunnelChamber& start = net.chambers[static_cast<std::size_t>(net.start_chamber)];
  EXPECT_TRUE(start.box().contains(*world.start_region_W));
  motion::CollisionChecker::Config cc;
  cc.radius_m = kRobotRadiusM;
  const motion::CollisionChecker checker(world.mesh, cc);
  const render::DepthRenderer rays(world.mesh, {});
  const motion::StartPoseSampler::Config sc;
  const auto starts = motion::StartPoseSampler::sampleInWorld(checker, world, 3, 7, sc);
  ASSERT_EQ(starts.size(), 3U);
  for (const Eigen::Vector3d& p : starts) {
    EXPECT_TRUE(world.start_region_W->contains(p)) << p.transpose();
    EXPECT_GT(checker.clearance(p, 1.0), kRobotRadiusM + sc.clearance_margin_m);
    // In the chamber's air, not in rock: the floor is right below and the ceiling above.
    const auto down = rays.castRay(p, -Eigen::Vector3d::UnitZ(), kFarM), up = rays.castRay(p, Eigen::Vector3d::UnitZ(), kFarM);
    ASSERT_TRUE(down && up);
    EXPECT_NEAR(*down, sc.height_above_floor_m, 0.05);
    EXPECT_GT(*up, start.size_m.z() - sc.height_above_floor_m - 0.5);
  }
}

TEST(ProceduralTunnels, TriangleCountAndBoxStayModerate) {
  const World world = ProceduralTunnels().generate();
  EXPECT_GE(world.mesh.triangleCount(), 20000U);
  EXPECT_LE(world.mesh.triangleCount(), 250000U);
  EXPECT_LE(world.bounds_W.sizes().head<2>().maxCoeff(), 120.0);
  EXPECT_LE(world.bounds_W.sizes().z(), 11.5);
}

}  // namespace
}  // namespace murmur::scene

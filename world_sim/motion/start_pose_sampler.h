#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/scene/world.h"

namespace murmur::motion {

/// Seeded sampling of robot start positions in free space near the floor.
struct StartPoseSampler {
  struct Config {
    double floor_z_m = 0.0;           ///< height of the floor in W (0 in sampleInWorld: the sampling box's lowest z)
    double height_above_floor_m = 1.0;  ///< start height over the floor below
    double clearance_margin_m = 0.5;  ///< extra free distance beyond the robot radius (the launch site robots may assume free)
    double min_separation_m = 1.5;    ///< between any two starts
    double border_m = 0.5;            ///< kept away from the world bounds in x and y
    int max_attempts = 20000;         ///< samples tried before the start is reported impossible
    /// The box sampleInWorld samples in, frame W, over the world's own start region (a mesh
    /// world has none: its box holds the outdoors too). Off while min > max on every axis.
    Eigen::Vector3d region_min_m{1.0, 1.0, 1.0};
    Eigen::Vector3d region_max_m{-1.0, -1.0, -1.0};  ///< max corner of that box

    template <class V>
    void visitFields(V& v) {
      v("floor_z_m", floor_z_m); v("height_above_floor_m", height_above_floor_m);
      v("clearance_margin_m", clearance_margin_m); v("min_separation_m", min_separation_m);
      v("border_m", border_m); v("max_attempts", max_attempts);
      v("region_min_m", region_min_m); v("region_max_m", region_max_m);
    }
    /// True when region_min_m/max_m give a box.
    bool hasRegion() const { return (region_min_m.array() <= region_max_m.array()).all(); }
    void validate(murmur::config::Issues& issues) const;
  };

  /// Up to `count` positions inside bounds_W (fewer if max_attempts runs out), deterministic in seed.
  static std::vector<Eigen::Vector3d> sample(const CollisionChecker& checker, const Eigen::AlignedBox3d& bounds_W,
                                             int count, std::uint64_t seed, const Config& config);
  /// Up to `count` positions for robots in `world`: inside config's region when it gives one,
  /// else the world's start region when it has one, else anywhere in its bounds; a floor_z_m of
  /// 0 stands for that box's lowest z. Deterministic in seed.
  static std::vector<Eigen::Vector3d> sampleInWorld(const CollisionChecker& checker, const scene::World& world,
                                                    int count, std::uint64_t seed, Config config);
};

}  // namespace murmur::motion

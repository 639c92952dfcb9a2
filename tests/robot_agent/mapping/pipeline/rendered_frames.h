#pragma once

// Test support: depth frames rendered by world_sim's Embree renderer in a closed box room built
// here and in the AWS small warehouse (shared data), as depth images for the pipeline.

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/sensor/depth_image.h"
#include "robot_agent/mapping/frame/point_cloud.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "tests/support/shared_data.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/primitives.h"
#include "world_sim/scene/triangle_mesh.h"
#include "world_sim/scene/world_config.h"

namespace murmur::mapping::test {

/// One rendered depth frame with its poses.
struct RenderedFrame {
  render::CameraModel camera;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();  ///< optical frame in W
  Eigen::Vector3d body_W = Eigen::Vector3d::Zero();          ///< robot position (grid centre)
  std::vector<std::uint16_t> depth_mm;

  /// The frame as the pipeline takes it.
  sensor::DepthImage view() const { return {camera, depth_mm, T_W_C}; }
};

/// A renderer over a mesh with one camera model (forward-facing, 90 deg, mounted 0.1 m ahead).
class FrameSource {
 public:
  FrameSource(const scene::TriangleMesh& mesh_W, int width, int height, double max_range_m)
      : renderer_(mesh_W, render::DepthRenderer::Config{}) {
    render::CameraModel::Config c;
    c.width = width;
    c.height = height;
    c.max_range_m = max_range_m;
    camera_ = render::CameraModel::fromConfig(c);
  }

  /// The frame seen by a robot at body_W with heading yaw_rad.
  RenderedFrame at(const Eigen::Vector3d& body_W, double yaw_rad) const {
    RenderedFrame f;
    f.camera = camera_;
    f.body_W = body_W;
    f.T_W_C = render::bodyPose(body_W, yaw_rad) * camera_.T_B_C;
    f.depth_mm.assign(camera_.pixelCount(), 0);
    renderer_.render(camera_, f.T_W_C, f.depth_mm);
    return f;
  }

 private:
  render::DepthRenderer renderer_;
  render::CameraModel camera_;
};

/// Closed room [-3.95, 4.05] x [-2.95, 3.05] x [-0.05, 3.05] m with a box pillar: planes mid-cell
/// for a 0.1 m grid (see docs/mapping.md, MC ray tracing test).
inline scene::TriangleMesh boxRoom() {
  scene::TriangleMesh mesh;
  const Eigen::Vector3d room_min(-3.95, -2.95, -0.05);
  const Eigen::Vector3d room_max(4.05, 3.05, 3.05);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = 0.5 * (room_min + room_max);
  mesh.append(scene::makeBox(room_max - room_min), T);
  const Eigen::Vector3d pillar_min(1.55, -0.45, -0.05);
  const Eigen::Vector3d pillar_max(2.05, 0.55, 3.05);
  T.translation() = 0.5 * (pillar_min + pillar_max);
  mesh.append(scene::makeBox(pillar_max - pillar_min), T);
  return mesh;
}

/// Path of the AWS small warehouse world file.
inline std::string awsWarehousePath() {
  return testing::sharedDataDir() + "/worlds/aws_small_warehouse/worlds/small_warehouse.world";
}

/// True when the warehouse is there; in CI a missing file is a failure, not a skip.
inline bool haveAwsWarehouse() {
  if (std::filesystem::exists(awsWarehousePath())) return true;
  if (std::getenv("CI") != nullptr) ADD_FAILURE() << "missing test data in CI: " << awsWarehousePath();
  return false;
}

/// The AWS warehouse's triangles (loaded once per process).
inline const scene::TriangleMesh& awsWarehouseMesh() {
  static const scene::TriangleMesh mesh = [] {
    scene::WorldConfig config;
    config.kind = scene::WorldKind::kSdf;
    config.path = awsWarehousePath();
    return scene::loadWorld(config).mesh;
  }();
  return mesh;
}

/// Free straight aisle of the AWS warehouse along +y at x = 0.75 m, 1.2 m up (checked with
/// CollisionChecker clearance > 0.5 m from y = -8 to 7).
inline Eigen::Vector3d awsAislePoint(double y_m) { return {0.75, y_m, 1.2}; }

/// Agreement metric of tests/robot_agent/mapping/update: over the cells of `box` observed
/// (log-odds != 0) in either grid, the fraction whose state (occupied l > 0, free l < 0,
/// unknown) is the same in both. `observed` gets the number of those cells.
inline double gridAgreement(const OccupancyGrid& a, const OccupancyGrid& b, const geometry::CellBox& box, long long& observed) {
  const auto sign = [](int v) { return (v > 0) - (v < 0); };
  long long agree = 0;
  observed = 0;
  for (int z = box.min.z(); z < box.max.z(); ++z)
    for (int y = box.min.y(); y < box.max.y(); ++y)
      for (int x = box.min.x(); x < box.max.x(); ++x) {
        const int la = a.rawLogOdds({x, y, z});
        const int lb = b.rawLogOdds({x, y, z});
        if (la == 0 && lb == 0) continue;
        ++observed;
        agree += sign(la) == sign(lb);
      }
  return observed == 0 ? 0.0 : static_cast<double>(agree) / static_cast<double>(observed);
}

/// Integrates a cloud's beams (all of them) into `grid`.
inline void integrateCloud(const PointCloud& cloud, OccupancyGrid& grid) {
  grid.integrate(BeamBatch{cloud.origin_W, cloud.points_W, cloud.in_range});
}

}  // namespace murmur::mapping::test

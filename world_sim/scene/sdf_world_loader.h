#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "world_sim/scene/world.h"

namespace murmur::scene {

/// SDF roll-pitch-yaw pose: R = Rz(yaw) Ry(pitch) Rx(roll) (extrinsic X-Y-Z), angles in radians.
Eigen::Isometry3d poseFromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);

/// Loads a Gazebo SDF world (or a single SDF model file) into a World, as Gazebo would place it:
/// <include> of model://NAME resolved against model_paths, inline and nested models,
/// model * link * visual pose composition, <visual> geometry (mesh, box, cylinder, sphere, plane)
/// with <scale>. One ModelPlacement per top-level model or include. The standard Gazebo includes
/// model://sun (a light: skipped), model://ground_plane (a 100 x 100 m plane at z = 0) and
/// model://asphalt_plane (a 200 x 200 x 0.1 m box) resolve without a Gazebo install when no model
/// path holds them; such a ground is cut to the other models' footprint plus 1 m (with a warning).
/// Not thread-safe per call.
class SdfWorldLoader {
 public:
  struct Config {
    /// Directories holding model folders, searched in order for model://NAME (like
    /// GAZEBO_MODEL_PATH). The world file's folder and its ../models are always searched last.
    std::vector<std::string> model_paths;

    template <class V>
    void visitFields(V& v) {
      v("model_paths", model_paths);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// Only the world-relative model paths.
  SdfWorldLoader() : config_() {}
  /// With extra model paths searched first.
  explicit SdfWorldLoader(Config config) : config_(std::move(config)) {}

  /// Parses `world_path` and every file it refers to. Throws WorldLoadError naming the file and model.
  World load(const std::string& world_path) const;

 private:
  Config config_;
};

}  // namespace murmur::scene

#pragma once

#include <cmath>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "world_sim/render/camera_model.h"
#include "world_sim/scene/world_config.h"

namespace murmur::tools {

/// Options of `world_sim render`: one depth image from a body pose.
struct RenderDepthOptions {
  scene::WorldConfig world;
  Eigen::Vector3d position_m{0.0, 0.0, 1.0};  ///< body position in W
  double yaw_deg = 0.0;                       ///< body heading about z, degrees (0 = +x)
  render::CameraModel::Config camera;         ///< default 160x120, 90 deg, 10 m, forward-facing
  std::string out_path = "depth.png";         ///< 16-bit PNG, depth in millimetres, 0 = no return
  std::string preview_path;                   ///< colourised 8-bit PNG; "" = out_path with _preview
  int threads = 1;
};

/// Options of `world_sim info`.
struct WorldInfoOptions {
  scene::WorldConfig world;
  bool list_models = false;  ///< also print one line per model placement
};

/// Options of `world_sim topdown`: height of the first surface seen from above, per cell.
struct TopDownOptions {
  scene::WorldConfig world;
  std::string out_path = "map.png";  ///< colourised 8-bit PNG (black = nothing below)
  std::string heights_path;          ///< optional 16-bit PNG of heights above the world's min z, mm
  double resolution_m = 0.05;        ///< cell edge
  double ceiling_m = std::numeric_limits<double>::quiet_NaN();  ///< look down from here (NaN = above everything)
};

/// Parses "x,y,z,yaw_deg" into the pose fields of options; false if malformed.
bool parsePose(const std::string& text, RenderDepthOptions& options);

/// Loads the world, renders, writes both PNGs. Messages to out, errors to err; 0 on success.
int renderDepthTool(const RenderDepthOptions& options, std::ostream& out, std::ostream& err);
/// Prints the bounding box, triangle and model counts (and the start region, if any). 0 on success.
int worldInfoTool(const WorldInfoOptions& options, std::ostream& out, std::ostream& err);
/// Writes a top-down height map of the world. 0 on success.
int topDownTool(const TopDownOptions& options, std::ostream& out, std::ostream& err);

}  // namespace murmur::tools

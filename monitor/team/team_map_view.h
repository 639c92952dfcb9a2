#pragma once

#include <cstddef>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace murmur::monitor {

/// A team GMM component as the dashboard's top-down map draws it.
struct MapEllipse {
  std::uint64_t id = 0;      ///< (robot:16, incarnation:16, counter:32)
  int robot = 0;             ///< owner
  Eigen::Vector3d mean_W = Eigen::Vector3d::Zero();       ///< metres, frame W
  Eigen::Matrix3d cov_W = Eigen::Matrix3d::Identity();    ///< m^2, frame W
  bool in_range = true;      ///< fitted to surface points (false: to no-return beams)
};

/// A Gaussian's k-sigma ellipsoid: semi-axes along the covariance's eigenvectors (ascending
/// eigenvalues) and the rotation that takes the unit sphere's axes onto them (right-handed).
struct Ellipsoid {
  Eigen::Vector3d semi_axes_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// The `sigma`-sigma ellipsoid of a covariance, or nullopt if it has no eigen-decomposition.
/// R diag(semi_axes^2) R^T = sigma^2 cov.
std::optional<Ellipsoid> ellipsoidOf(const Eigen::Matrix3d& cov, double sigma);

/// A view of a robot's view library (Sec. V-D).
struct ViewMarker {
  std::uint64_t id = 0;
  int robot = 0;             ///< the robot whose library announced it
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double gain_bits = 0.0;
};

/// What the monitor knows of the team's map from the deltas it overhears: components as
/// top-down ellipses and as 3D ellipsoids (both append-only, fetched incrementally) and the
/// views of every library.
/// Pure; not thread-safe.
class TeamMapView {
 public:
  struct Config {
    double sigma_scale = 2.0;           ///< ellipse and ellipsoid semi-axes in standard deviations
    bool in_range_only = true;          ///< keep only surface components (free-space ones clutter the map)
    std::size_t max_components = 500000;  ///< later components are counted but not kept
  };

  TeamMapView() = default;
  explicit TeamMapView(Config config) : config_(config) {}

  /// Adds a component (a repeated id is ignored); returns true if it was kept.
  bool addComponent(const MapEllipse& component);
  /// Adds or replaces a view.
  void upsertView(const ViewMarker& view);
  /// Removes a view (unknown ids are ignored).
  void removeView(std::uint64_t id);

  /// Number of ellipses kept.
  std::size_t ellipseCount() const { return ellipses_.size(); }
  /// Number of views known.
  std::size_t viewCount() const { return views_.size(); }
  /// Ellipses [since, since + max_count) as {"next", "total", "ellipses": [[robot, x_m, y_m, a_m, b_m, angle_rad], ...]}
  /// (a >= b semi-axes of the x-y marginal, angle of the a axis from +x).
  nlohmann::json ellipsesJson(std::size_t since, std::size_t max_count) const;
  /// Ellipsoids [since, since + max_count) as {"next", "total", "ellipsoids": [[robot, x_m, y_m,
  /// z_m, a_m, b_m, c_m, qx, qy, qz, qw], ...]}: semi-axes a <= b <= c along the rotated x, y, z
  /// axes. Same order and count as the ellipses.
  nlohmann::json ellipsoidsJson(std::size_t since, std::size_t max_count) const;
  /// Views as [[robot, x_m, y_m, yaw_rad, gain_bits, z_m], ...].
  nlohmann::json viewsJson() const;

 private:
  Config config_;
  std::unordered_set<std::uint64_t> seen_;
  std::vector<std::array<double, 6>> ellipses_;
  std::vector<std::array<float, 11>> ellipsoids_;  ///< float: mm on a map, half the memory
  std::map<std::uint64_t, ViewMarker> views_;
};

}  // namespace murmur::monitor

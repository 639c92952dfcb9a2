#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/scene/triangle_mesh.h"

namespace murmur::render {

/// Sensor noise: depth z' = z + N(0, sigma), sigma = sigma_a_m + sigma_b_per_m * z^2, and each
/// return dropped (encoded 0) with dropout_probability. Off by default.
struct DepthNoise {
  bool enabled = false;      ///< add the noise and the dropouts
  double sigma_a_m = 0.001;  ///< noise at zero depth
  double sigma_b_per_m = 0.0019;  ///< about 1.9 mm at 1 m, 4.8 cm at 5 m (structured-light class)
  double dropout_probability = 0.0;  ///< chance that a return is lost

  template <class V>
  void visitFields(V& v) {
    v("enabled", enabled); v("sigma_a_m", sigma_a_m); v("sigma_b_per_m", sigma_b_per_m);
    v("dropout_probability", dropout_probability);
  }
  void validate(murmur::config::Issues& issues) const;
};

/// Embree 3 ray caster over a static triangle mesh (frame W), built once. Renders depth images in
/// coherent packets (rtcIntersect8 on 4x2 or rtcIntersect16 on 4x4 pixel tiles) over its own
/// thread pool. render() calls are serialised internally; castRay() is thread-safe.
class DepthRenderer {
 public:
  struct Config {
    int threads = 1;      ///< threads per render() call, including the caller
    int packet_size = 16;  ///< 16 (4x4 tiles, rtcIntersect16) or 8 (4x2 tiles, rtcIntersect8)
    bool robust = false;   ///< Embree RTC_SCENE_FLAG_ROBUST (slower, avoids accuracy shortcuts)
    DepthNoise noise;      ///< sensor noise and dropouts

    template <class V>
    void visitFields(V& v) {
      v("threads", threads); v("packet_size", packet_size); v("robust", robust); v("noise", noise);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// Copies the mesh into an Embree scene and builds its BVH once. Throws std::runtime_error if Embree fails.
  DepthRenderer(const scene::TriangleMesh& mesh_W, const Config& config);
  /// Releases the Embree scene and device, joins the worker threads.
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  /// Depth image in millimetres (row-major, camera.width * camera.height entries, 0 = no return)
  /// for the optical frame at T_W_C. noise_seed drives the noise model (same seed, same image).
  void render(const CameraModel& camera, const Eigen::Isometry3d& T_W_C, std::span<std::uint16_t> depth_mm,
              std::uint64_t noise_seed = 0) const;
  /// Same image with one rtcIntersect1 per pixel, single-threaded (the benchmark baseline).
  void renderSingleRay(const CameraModel& camera, const Eigen::Isometry3d& T_W_C, std::span<std::uint16_t> depth_mm,
                       std::uint64_t noise_seed = 0) const;
  /// Distance to the first hit along the unit direction dir_W within max_range_m, if any.
  std::optional<double> castRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                double max_range_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace murmur::render

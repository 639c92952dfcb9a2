#include "world_sim/render/depth_renderer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

#include "common/geometry/splitmix64.h"
#include "world_sim/render/thread_pool.h"

namespace murmur::render {
namespace {

/// Counter-based noise: each pixel's draws depend only on (seed, pixel), so images do not depend
/// on the thread count or the tile order.
std::uint64_t mix(std::uint64_t x) { return geometry::mix64(x + geometry::kGoldenGamma); }
double unit(std::uint64_t x) { return (static_cast<double>(x >> 11) + 0.5) * 0x1.0p-53; }

std::uint16_t encode(double z_m, double max_range_m, const DepthNoise& noise, std::uint64_t seed, std::size_t pixel) {
  if (!(z_m <= max_range_m)) return 0;  // also rejects NaN and infinity (miss)
  if (noise.enabled) {
    const std::uint64_t h = mix(seed ^ mix(pixel));
    if (noise.dropout_probability > 0.0 && unit(mix(h + 1)) < noise.dropout_probability) return 0;
    const double sigma = noise.sigma_a_m + noise.sigma_b_per_m * z_m * z_m;
    const double gauss = std::sqrt(-2.0 * std::log(unit(h))) * std::cos(2.0 * M_PI * unit(mix(h + 2)));
    z_m += sigma * gauss;
    if (z_m <= 0.0 || z_m > max_range_m) return 0;
  }
  return static_cast<std::uint16_t>(std::min(65535L, std::lround(z_m * 1000.0)));
}

/// Packet types for 8 and 16 lanes, and the matching Embree call.
template <int N>
struct Packet;
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  static constexpr int kTileW = 4, kTileH = 2;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect8(valid, s, c, r); }
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  static constexpr int kTileW = 4, kTileH = 4;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect16(valid, s, c, r); }
};

}  // namespace

struct DepthRenderer::Impl {
  Config config;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ThreadPool pool;

  Impl(const scene::TriangleMesh& mesh, const Config& c) : config(c), pool(std::max(1, c.threads)) {
    device = rtcNewDevice(nullptr);
    if (device == nullptr) throw std::runtime_error("Embree device creation failed");
    scene = rtcNewScene(device);
    // ROBUST costs about a quarter of the throughput; the default intersector showed no cracks
    // along shared edges in the tests (tessellated floor), so it is opt-in.
    if (c.robust) rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);  // built once, traced millions of times
    if (mesh.triangleCount() > 0) {
      RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                             3 * sizeof(float), mesh.vertexCount()));
      std::copy(mesh.vertices.begin(), mesh.vertices.end(), v);
      auto* i = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
          geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), mesh.triangleCount()));
      std::copy(mesh.indices.begin(), mesh.indices.end(), i);
      rtcCommitGeometry(geom);
      rtcAttachGeometry(scene, geom);
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw std::runtime_error("Embree scene build failed");
  }
  ~Impl() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }

  template <int N>
  void renderTileRow(const CameraModel& cam, const Eigen::Isometry3d& T_W_C, std::span<std::uint16_t> out,
                     std::uint64_t seed, int tile_row) const {
    using P = Packet<N>;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    // Direction with unit z in C, so the hit distance t is the depth z directly:
    // d_W(u, v) = d00 + u * du + v * dv (R_W_C applied once per frame, not per pixel).
    const Eigen::Matrix3d R = T_W_C.linear();
    const Eigen::Vector3f du = (R.col(0) / cam.fx).cast<float>();
    const Eigen::Vector3f dv = (R.col(1) / cam.fy).cast<float>();
    const Eigen::Vector3f d00 = (R * cam.ray_C(0, 0)).cast<float>();
    const Eigen::Vector3f o = T_W_C.translation().cast<float>();
    const float tfar = static_cast<float>(cam.max_range_m);
    const int v0 = tile_row * P::kTileH;
    alignas(64) typename P::RayHit rh;
    alignas(64) int valid[N];
    for (int k = 0; k < N; ++k) {  // fields Embree only reads
      rh.ray.org_x[k] = o.x(); rh.ray.org_y[k] = o.y(); rh.ray.org_z[k] = o.z();
      rh.ray.tnear[k] = 0.0F;
      rh.ray.time[k] = 0.0F;
      rh.ray.mask[k] = 0xFFFFFFFFU;
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.ray.flags[k] = 0;
    }
    for (int u0 = 0; u0 < cam.width; u0 += P::kTileW) {
      for (int k = 0; k < N; ++k) {
        const int u = u0 + k % P::kTileW, v = v0 + k / P::kTileW;
        valid[k] = (u < cam.width && v < cam.height) ? -1 : 0;
        const Eigen::Vector3f d = d00 + static_cast<float>(u) * du + static_cast<float>(v) * dv;
        rh.ray.dir_x[k] = d.x(); rh.ray.dir_y[k] = d.y(); rh.ray.dir_z[k] = d.z();
        rh.ray.tfar[k] = tfar;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      P::intersect(valid, scene, &context, &rh);
      for (int k = 0; k < N; ++k) {
        if (valid[k] == 0) continue;
        const int u = u0 + k % P::kTileW, v = v0 + k / P::kTileW;
        const auto pixel = static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width) + static_cast<std::size_t>(u);
        const double z = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar[k]
                                                                      : std::numeric_limits<double>::infinity();
        out[pixel] = encode(z, cam.max_range_m, config.noise, seed, pixel);
      }
    }
  }
};

void DepthNoise::validate(murmur::config::Issues& issues) const {
  issues.check(sigma_a_m >= 0.0, "sigma_a_m", "must be >= 0");
  issues.check(sigma_b_per_m >= 0.0, "sigma_b_per_m", "must be >= 0");
  issues.check(dropout_probability >= 0.0 && dropout_probability <= 1.0, "dropout_probability", "must be in [0, 1]");
}

void DepthRenderer::Config::validate(murmur::config::Issues& issues) const {
  issues.check(threads >= 1 && threads <= 64, "threads", "must be in [1, 64]");
  issues.check(packet_size == 8 || packet_size == 16, "packet_size", "must be 8 or 16");
  issues.nested("noise", noise);
}

DepthRenderer::DepthRenderer(const scene::TriangleMesh& mesh_W, const Config& config)
    : impl_(std::make_unique<Impl>(mesh_W, config)) {}

DepthRenderer::~DepthRenderer() = default;

void DepthRenderer::render(const CameraModel& camera, const Eigen::Isometry3d& T_W_C,
                           std::span<std::uint16_t> depth_mm, std::uint64_t noise_seed) const {
  assert(depth_mm.size() == camera.pixelCount());
  const bool wide = impl_->config.packet_size == 16;
  const int tile_h = wide ? Packet<16>::kTileH : Packet<8>::kTileH;
  const auto rows = static_cast<std::size_t>((camera.height + tile_h - 1) / tile_h);
  impl_->pool.parallelFor(rows, [&](std::size_t row) {
    if (wide) {
      impl_->renderTileRow<16>(camera, T_W_C, depth_mm, noise_seed, static_cast<int>(row));
    } else {
      impl_->renderTileRow<8>(camera, T_W_C, depth_mm, noise_seed, static_cast<int>(row));
    }
  });
}

void DepthRenderer::renderSingleRay(const CameraModel& camera, const Eigen::Isometry3d& T_W_C,
                                    std::span<std::uint16_t> depth_mm, std::uint64_t noise_seed) const {
  assert(depth_mm.size() == camera.pixelCount());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // Same ray set-up as the packet path, so the comparison isolates the intersection calls.
  const Eigen::Matrix3d R = T_W_C.linear();
  const Eigen::Vector3f du = (R.col(0) / camera.fx).cast<float>();
  const Eigen::Vector3f dv = (R.col(1) / camera.fy).cast<float>();
  const Eigen::Vector3f d00 = (R * camera.ray_C(0, 0)).cast<float>();
  const Eigen::Vector3f o = T_W_C.translation().cast<float>();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3f d = d00 + static_cast<float>(u) * du + static_cast<float>(v) * dv;
      RTCRayHit rh{};
      rh.ray.org_x = o.x(); rh.ray.org_y = o.y(); rh.ray.org_z = o.z();
      rh.ray.dir_x = d.x(); rh.ray.dir_y = d.y(); rh.ray.dir_z = d.z();
      rh.ray.tfar = static_cast<float>(camera.max_range_m);
      rh.ray.mask = 0xFFFFFFFFU;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(impl_->scene, &context, &rh);
      const auto pixel = static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(u);
      const double z = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar : std::numeric_limits<double>::infinity();
      depth_mm[pixel] = encode(z, camera.max_range_m, impl_->config.noise, noise_seed, pixel);
    }
  }
}

std::optional<double> DepthRenderer::castRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                             double max_range_m) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin_W.x());
  rh.ray.org_y = static_cast<float>(origin_W.y());
  rh.ray.org_z = static_cast<float>(origin_W.z());
  rh.ray.dir_x = static_cast<float>(dir_W.x());
  rh.ray.dir_y = static_cast<float>(dir_W.y());
  rh.ray.dir_z = static_cast<float>(dir_W.z());
  rh.ray.tfar = static_cast<float>(max_range_m);
  rh.ray.mask = 0xFFFFFFFFU;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return static_cast<double>(rh.ray.tfar);
}

}  // namespace murmur::render

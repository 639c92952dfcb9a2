#include "world_sim/tools/world_tools.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "world_sim/render/depth_renderer.h"

namespace murmur::tools {
namespace {

constexpr int kMaxMapPixels = 8000 * 8000;

std::string previewPathFor(const std::string& out_path) {
  const std::filesystem::path p(out_path);
  return (p.parent_path() / (p.stem().string() + "_preview.png")).string();
}

std::string describe(const scene::WorldConfig& world) {
  switch (world.kind) {
    case scene::WorldKind::kProcedural: return "procedural warehouse (seed " + std::to_string(world.procedural.seed) + ")";
    case scene::WorldKind::kOffice: return "procedural office (seed " + std::to_string(world.office.seed) + ")";
    case scene::WorldKind::kTunnels: return "procedural tunnels (seed " + std::to_string(world.tunnels.seed) + ")";
    case scene::WorldKind::kSdf: return "SDF world " + world.path;
    case scene::WorldKind::kMesh: return "mesh " + world.path;
  }
  return "?";
}

/// Colourises values in [lo, hi] (0 where mask is 0) with the turbo colour map.
cv::Mat colourise(const cv::Mat& values, const cv::Mat& mask, double lo, double hi) {
  cv::Mat scaled;
  values.convertTo(scaled, CV_8U, 255.0 / std::max(1e-9, hi - lo), -lo * 255.0 / std::max(1e-9, hi - lo));
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), mask == 0);
  return colour;
}

bool writePng(const std::string& path, const cv::Mat& image, std::ostream& err) {
  try {
    if (cv::imwrite(path, image)) return true;
  } catch (const cv::Exception& e) {
    err << "error: cannot write " << path << ": " << e.what() << "\n";
    return false;
  }
  err << "error: cannot write " << path << "\n";
  return false;
}

template <class F>
int guarded(std::ostream& err, F&& body) {
  try {
    return body();
  } catch (const scene::WorldLoadError& e) {
    err << "error: " << e.what() << "\n";
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
  }
  return 1;
}

}  // namespace

bool parsePose(const std::string& text, RenderDepthOptions& options) {
  std::stringstream in(text);
  std::vector<double> v;
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (item.find_first_not_of(" \t", used) != std::string::npos) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  if (v.size() != 4) return false;
  options.position_m = Eigen::Vector3d(v[0], v[1], v[2]);
  options.yaw_deg = v[3];
  return true;
}

int renderDepthTool(const RenderDepthOptions& options, std::ostream& out, std::ostream& err) {
  murmur::config::Issues issues;
  options.camera.validate(issues);
  if (!issues.empty()) {
    for (const auto& issue : issues.all()) err << "error: camera." << issue.key << ": " << issue.reason << "\n";
    return 2;
  }
  return guarded(err, [&] {
    const scene::World world = scene::loadWorld(options.world);
    render::DepthRenderer::Config rc;
    rc.threads = std::clamp(options.threads, 1, 64);
    const render::DepthRenderer renderer(world.mesh, rc);
    const render::CameraModel camera = render::CameraModel::fromConfig(options.camera);
    const Eigen::Isometry3d T_W_C = render::bodyPose(options.position_m, options.yaw_deg * M_PI / 180.0) * camera.T_B_C;
    cv::Mat depth(camera.height, camera.width, CV_16UC1);
    renderer.render(camera, T_W_C, std::span<std::uint16_t>(depth.ptr<std::uint16_t>(), camera.pixelCount()));
    const cv::Mat mask = depth > 0;
    const int returns = cv::countNonZero(mask);
    double lo = 0.0, hi = 0.0;
    if (returns > 0) cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, mask);
    const std::string preview = options.preview_path.empty() ? previewPathFor(options.out_path) : options.preview_path;
    if (!writePng(options.out_path, depth, err)) return 1;
    if (!writePng(preview, colourise(depth, mask, 0.0, camera.max_range_m * 1000.0), err)) return 1;
    out << describe(options.world) << ": " << world.mesh.triangleCount() << " triangles\n"
        << "rendered " << camera.width << "x" << camera.height << " from (" << options.position_m.transpose()
        << ") yaw " << options.yaw_deg << " deg: " << returns << " returns, depth " << lo / 1000.0 << " .. "
        << hi / 1000.0 << " m\nwrote " << options.out_path << " (16-bit mm) and " << preview << "\n";
    return 0;
  });
}

int worldInfoTool(const WorldInfoOptions& options, std::ostream& out, std::ostream& err) {
  return guarded(err, [&] {
    const scene::World world = scene::loadWorld(options.world);
    const Eigen::AlignedBox3d& b = world.bounds_W;
    out << describe(options.world) << "\n"
        << "models: " << world.models.size() << "\n"
        << "triangles: " << world.mesh.triangleCount() << "\n"
        << "vertices: " << world.mesh.vertexCount() << "\n";
    if (!b.isEmpty()) {
      out << "bounds min: " << b.min().transpose() << " m\n"
          << "bounds max: " << b.max().transpose() << " m\n"
          << "size: " << b.sizes().transpose() << " m\n";
    }
    if (world.start_region_W) {
      out << "start region min: " << world.start_region_W->min().transpose() << " m\n"
          << "start region max: " << world.start_region_W->max().transpose() << " m\n";
    }
    for (const std::string& w : world.warnings) out << "warning: " << w << "\n";
    if (options.list_models) {
      for (const scene::ModelPlacement& m : world.models) {
        out << "  " << m.name << "  " << m.source << "  at (" << m.T_W_M.translation().transpose() << ")  "
            << m.triangle_count << " triangles\n";
      }
    }
    return 0;
  });
}

int topDownTool(const TopDownOptions& options, std::ostream& out, std::ostream& err) {
  if (!(options.resolution_m > 0.0)) {
    err << "error: resolution_m must be > 0\n";
    return 2;
  }
  return guarded(err, [&] {
    const scene::World world = scene::loadWorld(options.world);
    if (world.bounds_W.isEmpty()) throw scene::WorldLoadError("world has no triangles");
    const Eigen::AlignedBox3d& b = world.bounds_W;
    const int cols = static_cast<int>(std::ceil(b.sizes().x() / options.resolution_m));
    const int rows = static_cast<int>(std::ceil(b.sizes().y() / options.resolution_m));
    if (static_cast<double>(cols) * rows > kMaxMapPixels) {
      err << "error: map of " << cols << "x" << rows << " cells is too large; raise resolution_m\n";
      return 2;
    }
    const double top = std::isnan(options.ceiling_m) ? b.max().z() + 1.0 : options.ceiling_m;
    const render::DepthRenderer renderer(world.mesh, {});
    cv::Mat height(rows, cols, CV_32FC1, cv::Scalar(0.0F));
    cv::Mat mask(rows, cols, CV_8UC1, cv::Scalar(0));
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        // Image rows go from +y (top) to -y, columns from -x to +x: north up, as on a map.
        const Eigen::Vector3d o(b.min().x() + (c + 0.5) * options.resolution_m,
                                b.max().y() - (r + 0.5) * options.resolution_m, top);
        const std::optional<double> d = renderer.castRay(o, -Eigen::Vector3d::UnitZ(), top - b.min().z() + 1e-3);
        if (!d) continue;
        height.at<float>(r, c) = static_cast<float>(top - *d - b.min().z());
        mask.at<std::uint8_t>(r, c) = 255;
      }
    }
    const double span_m = std::max(1e-3, std::min(top, b.max().z()) - b.min().z());
    if (!writePng(options.out_path, colourise(height, mask, 0.0, span_m), err)) return 1;
    if (!options.heights_path.empty()) {
      cv::Mat mm;
      height.convertTo(mm, CV_16U, 1000.0);
      if (!writePng(options.heights_path, mm, err)) return 1;
    }
    out << describe(options.world) << ": " << cols << "x" << rows << " cells of " << options.resolution_m
        << " m, x " << b.min().x() << " .. " << b.max().x() << ", y " << b.max().y() << " (top) .. " << b.min().y()
        << ", heights 0 .. " << span_m << " m above z = " << b.min().z() << "\nwrote " << options.out_path << "\n";
    return 0;
  });
}

}  // namespace murmur::tools

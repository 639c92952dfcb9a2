#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace murmur::mapping {

/// Image coordinates of the pixel a point came from.
struct PixelIndex {
  std::uint16_t u = 0;  ///< column, grows to the right
  std::uint16_t v = 0;  ///< row, grows downwards
};

/// Points of one depth frame in the world frame W, structure of arrays (all the same length).
/// Reuse one instance across frames: clear() keeps the capacity.
struct PointCloud {
  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();  ///< sensor origin (camera centre) in W
  int width = 0;                                       ///< width of the image pixels index into
  int height = 0;                                      ///< height of the image pixels index into
  std::vector<Eigen::Vector3f> points_W;               ///< metres, frame W
  std::vector<PixelIndex> pixels;                      ///< source pixel of each point
  std::vector<std::uint8_t> in_range;                  ///< 1: a return; 0: no-return beam at max range

  /// Number of points (returns and no-return beams).
  std::size_t size() const { return points_W.size(); }
  /// Empties the cloud, keeping the buffers' capacity.
  void clear() {
    points_W.clear();
    pixels.clear();
    in_range.clear();
  }
  /// Number of points that are returns within range.
  std::size_t countInRange() const {
    std::size_t n = 0;
    for (const std::uint8_t f : in_range) n += f;
    return n;
  }
};

}  // namespace murmur::mapping

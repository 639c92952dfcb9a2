#pragma once

#include <cstdint>
#include <span>

namespace murmur::mapping {

/// Non-owning view of one depth image (idl/depth_frame.idl conventions). Pixel (u, v): u to the
/// right, v downwards; the ray of (u, v) in the optical frame C is
/// ((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1). Depth is z in C, in millimetres; 0 = no return.
struct DepthFrameView {
  int width = 0;                            ///< pixels
  int height = 0;                           ///< pixels
  float fx = 0.0F;                          ///< focal length, pixels
  float fy = 0.0F;                          ///< focal length, pixels
  float cx = 0.0F;                          ///< principal point, pixels
  float cy = 0.0F;                          ///< principal point, pixels
  float max_range_m = 0.0F;                 ///< sensor max range (along the ray)
  std::span<const std::uint16_t> depth_mm;  ///< row-major, width * height entries
};

}  // namespace murmur::mapping

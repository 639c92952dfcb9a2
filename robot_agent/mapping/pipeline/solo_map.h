#pragma once

#include <cstdint>
#include <span>

#include "robot_agent/mapping/pipeline/frame_mapper.h"

namespace murmur::mapping {

/// What inserting components from elsewhere (a teammate, a checkpoint) into a SoloMap did.
struct InsertResult {
  std::size_t inserted = 0;    ///< new to the store
  std::size_t duplicates = 0;  ///< ids already held: neither inserted nor traced again
  std::size_t invalid = 0;     ///< refused by the store (non-finite, non-SPD, negative support)
  TraceResult trace;           ///< of the inserted, those ray traced into the grid
};

/// One robot's map without a team: the global GMM and the pipeline that maps into it, each
/// frame's evidence applied as it comes (the store gains the frame's components and support
/// increments). For a single robot's tools, tests and benchmarks; a robot of a team keeps its
/// store in sharing::TeamMap instead. Pure, like FrameMapper; not thread-safe.
class SoloMap {
 public:
  SoloMap(const FrameMapper::Config& config, std::uint16_t robot, std::uint16_t incarnation,
          FrameMapper::TimeSource now_s = {});

  /// FrameMapper::process against this store, then its evidence applied to it.
  FrameResult process(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W, std::uint64_t seed);
  /// Re-centres the grid (FrameMapper::slideTo).
  SlideResult slideTo(const Eigen::Vector3d& robot_position_W, std::uint64_t seed) {
    return mapper_.slideTo(robot_position_W, seed, store_);
  }
  /// Inserts components from elsewhere (at wire precision) and ray traces the new ones whose
  /// beams meet the local box into the grid.
  InsertResult insert(std::span<const GaussianComponent> components, std::uint64_t seed);
  /// Sets a stored component's support to `support` and, when it rose, ray traces the beams the
  /// raise adds (FrameMapper::traceRaise). False if unknown or invalid.
  bool raiseSupport(ComponentId id, float support, std::uint64_t seed);
  /// Sets a stored component's support without ray tracing anything. False if unknown or invalid.
  bool setSupport(ComponentId id, float support) { return store_.setSupport(id, support); }

  const GmmStore& store() const { return store_; }
  const OccupancyGrid& grid() const { return mapper_.grid(); }
  const FrameMapper& mapper() const { return mapper_; }

 private:
  GmmStore store_;
  FrameMapper mapper_;
};

}  // namespace murmur::mapping

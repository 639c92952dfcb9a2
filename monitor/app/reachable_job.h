#pragma once

#include <future>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "monitor/evaluation/reachable_volume.h"

namespace murmur::monitor {

/// A finished background computation of the reachable volume.
struct ReachableResult {
  std::optional<ReachableVolume> volume;  ///< empty when it was stopped or failed
  double wall_s = 0.0;                    ///< how long it took
  std::string error;                      ///< why it failed (e.g. out of memory); empty otherwise
};

/// Computes a ReachableVolume on a thread of its own, so that the monitor keeps evaluating frames
/// meanwhile. The thread owns copies of its inputs and hands its result back through a future; the
/// destructor asks it to stop and joins it. Not thread-safe itself: one owner polls it.
class ReachableJob {
 public:
  /// Starts the computation at once.
  ReachableJob(scene::TriangleMesh mesh_W, const CellLattice& lattice, const Eigen::AlignedBox3d& region_W,
               std::vector<Eigen::Vector3d> seeds_W, const ReachableVolume::Config& config);
  ~ReachableJob();
  ReachableJob(const ReachableJob&) = delete;
  ReachableJob& operator=(const ReachableJob&) = delete;

  /// True once the result is ready (or already taken).
  bool done() const;
  /// Waits at most wait_s for the result; returns it once (empty while running, and after it was taken).
  std::optional<ReachableResult> take(double wait_s = 0.0);

 private:
  std::future<ReachableResult> result_;
  bool taken_ = false;
  std::jthread thread_;  // last: destroyed (stop requested, joined) before the future
};

}  // namespace murmur::monitor

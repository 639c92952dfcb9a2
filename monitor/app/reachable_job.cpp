#include "monitor/app/reachable_job.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#include "common/util/steady_clock.h"

namespace murmur::monitor {

ReachableJob::ReachableJob(scene::TriangleMesh mesh_W, const CellLattice& lattice, const Eigen::AlignedBox3d& region_W,
                           std::vector<Eigen::Vector3d> seeds_W, const ReachableVolume::Config& config) {
  std::promise<ReachableResult> promise;
  result_ = promise.get_future();
  thread_ = std::jthread([mesh = std::move(mesh_W), lattice, region_W, seeds = std::move(seeds_W), config,
                          promise = std::move(promise)](std::stop_token stop) mutable {
    const double start_s = util::steadySeconds();
    ReachableResult result;
    try {
      result.volume = ReachableVolume::compute(mesh, lattice, region_W, seeds, config, std::move(stop));
    } catch (const std::exception& e) {  // std::bad_alloc in a world too large: no coverage, the monitor goes on
      result.error = e.what();
    }
    result.wall_s = util::steadySeconds() - start_s;
    promise.set_value(std::move(result));
  });
}

ReachableJob::~ReachableJob() = default;

bool ReachableJob::done() const {
  return taken_ || result_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

std::optional<ReachableResult> ReachableJob::take(double wait_s) {
  if (taken_) return std::nullopt;
  if (result_.wait_for(std::chrono::duration<double>(std::max(0.0, wait_s))) != std::future_status::ready) return std::nullopt;
  taken_ = true;
  return result_.get();
}

}  // namespace murmur::monitor

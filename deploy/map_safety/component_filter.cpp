#include "deploy/map_safety/component_filter.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace murmur::map_safety {

bool ComponentFilter::keeps(const mapping::GaussianComponent& c) const {
  if (only_robot > 0 && c.id.robot() != only_robot) return false;
  if (drop_no_return && !c.in_range) return false;
  if (drop_thicker_than_m > 0.0 && c.in_range) {
    const float smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f>(c.covariance, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (std::sqrt(std::max(0.0F, smallest)) > drop_thicker_than_m) return false;
  }
  return true;
}

std::size_t mergeFiltered(const mapping::GmmStore& from, const ComponentFilter& filter, mapping::GmmStore& into) {
  std::size_t left_out = 0;
  for (const mapping::GmmStore::Entry* e : from.all())
    if (!filter.keeps(e->component) || into.insert(e->component) != mapping::GmmStore::Status::kOk) ++left_out;
  return left_out;
}

}  // namespace murmur::map_safety

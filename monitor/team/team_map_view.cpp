#include "monitor/team/team_map_view.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace murmur::monitor {

namespace {

double roundMm(double v) { return std::round(v * 1000.0) / 1000.0; }  // mm is plenty on a map

}  // namespace

std::optional<Ellipsoid> ellipsoidOf(const Eigen::Matrix3d& cov, double sigma) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return std::nullopt;
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  Ellipsoid out;
  out.semi_axes_m = sigma * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  out.rotation = Eigen::Quaterniond(R).normalized();
  return out;
}

bool TeamMapView::addComponent(const MapEllipse& c) {
  if (config_.in_range_only && !c.in_range) return false;
  if (ellipses_.size() >= config_.max_components) return false;
  if (!c.mean_W.allFinite() || !c.cov_W.allFinite()) return false;
  const std::optional<Ellipsoid> solid = ellipsoidOf(c.cov_W, config_.sigma_scale);
  if (!solid) return false;
  if (!seen_.insert(c.id).second) return false;
  // The x-y marginal of the Gaussian: its covariance is the top-left 2x2 block.
  const Eigen::Matrix2d cov_xy = c.cov_W.topLeftCorner<2, 2>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov_xy);
  const Eigen::Vector2d lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  ellipses_.push_back({static_cast<double>(c.robot), c.mean_W.x(), c.mean_W.y(), config_.sigma_scale * std::sqrt(lambda(1)),
                       config_.sigma_scale * std::sqrt(lambda(0)), std::atan2(major.y(), major.x())});
  const Eigen::Vector3d& s = solid->semi_axes_m;
  const Eigen::Quaterniond& q = solid->rotation;
  ellipsoids_.push_back({static_cast<float>(c.robot), static_cast<float>(c.mean_W.x()), static_cast<float>(c.mean_W.y()),
                         static_cast<float>(c.mean_W.z()), static_cast<float>(s.x()), static_cast<float>(s.y()),
                         static_cast<float>(s.z()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                         static_cast<float>(q.z()), static_cast<float>(q.w())});
  return true;
}

void TeamMapView::upsertView(const ViewMarker& view) { views_[view.id] = view; }

void TeamMapView::removeView(std::uint64_t id) { views_.erase(id); }

nlohmann::json TeamMapView::ellipsesJson(std::size_t since, std::size_t max_count) const {
  const std::size_t begin = std::min(since, ellipses_.size());
  const std::size_t end = begin + std::min(max_count, ellipses_.size() - begin);
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = begin; i < end; ++i) {
    const auto& e = ellipses_[i];
    list.push_back({static_cast<int>(e[0]), roundMm(e[1]), roundMm(e[2]), roundMm(e[3]), roundMm(e[4]), roundMm(e[5])});
  }
  return {{"next", end}, {"total", ellipses_.size()}, {"ellipses", list}};
}

nlohmann::json TeamMapView::ellipsoidsJson(std::size_t since, std::size_t max_count) const {
  const std::size_t begin = std::min(since, ellipsoids_.size());
  const std::size_t end = begin + std::min(max_count, ellipsoids_.size() - begin);
  auto unit = [](float v) { return std::round(static_cast<double>(v) * 1e4) / 1e4; };
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = begin; i < end; ++i) {
    const auto& e = ellipsoids_[i];
    list.push_back({static_cast<int>(e[0]), roundMm(e[1]), roundMm(e[2]), roundMm(e[3]), roundMm(e[4]), roundMm(e[5]),
                    roundMm(e[6]), unit(e[7]), unit(e[8]), unit(e[9]), unit(e[10])});
  }
  return {{"next", end}, {"total", ellipsoids_.size()}, {"ellipsoids", list}};
}

nlohmann::json TeamMapView::viewsJson() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [id, v] : views_) list.push_back({v.robot, v.p_W.x(), v.p_W.y(), v.yaw_rad, v.gain_bits, v.p_W.z()});
  return list;
}

}  // namespace murmur::monitor

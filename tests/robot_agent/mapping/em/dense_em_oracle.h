#pragma once

// Test oracle: textbook dense EM for a full-covariance 3D Gaussian mixture (Bishop, PRML 9.2.2),
// in double precision, every point against every component, the N x J responsibility matrix
// stored, two-pass covariances. The only addition is the same eigenvalue floor the fast fitter
// applies, so both optimise the same model. Slow on purpose.

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping::testing {

/// Output of the dense EM.
struct DenseEmResult {
  std::vector<GaussianComponent> components;  ///< support = sum of responsibilities
  std::vector<double> mean_log_likelihood;    ///< per iteration, at its E-step, nats/point
};

/// Runs `iterations` dense EM iterations from `initial` (weights = normalised supports).
inline DenseEmResult denseEm(std::span<const Eigen::Vector3f> points, std::span<const GaussianComponent> initial,
                             int iterations, double covariance_floor_m2) {
  const std::size_t n = points.size();
  const std::size_t J = initial.size();
  std::vector<Eigen::Vector3d> mean(J);
  std::vector<Eigen::Matrix3d> cov(J);
  std::vector<double> weight(J);
  double total = 0;
  for (const GaussianComponent& c : initial) total += c.support;
  for (std::size_t j = 0; j < J; ++j) {
    mean[j] = initial[j].mean_W.cast<double>();
    cov[j] = initial[j].covariance.cast<double>();
    weight[j] = initial[j].support / total;
  }
  std::vector<double> resp(n * J);
  DenseEmResult result;
  for (int it = 0; it < iterations; ++it) {
    // E-step.
    std::vector<Eigen::Matrix3d> precision(J);
    std::vector<double> log_norm(J);
    for (std::size_t j = 0; j < J; ++j) {
      precision[j] = cov[j].inverse();
      log_norm[j] = std::log(weight[j]) - 0.5 * std::log(cov[j].determinant()) - 1.5 * std::log(2.0 * M_PI);
    }
    double ll = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d x = points[i].cast<double>();
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < J; ++j) {
        const Eigen::Vector3d d = x - mean[j];
        resp[i * J + j] = log_norm[j] - 0.5 * d.dot(precision[j] * d);
        best = std::max(best, resp[i * J + j]);
      }
      double s = 0;
      for (std::size_t j = 0; j < J; ++j) s += std::exp(resp[i * J + j] - best);
      ll += best + std::log(s);
      for (std::size_t j = 0; j < J; ++j) resp[i * J + j] = std::exp(resp[i * J + j] - best) / s;
    }
    result.mean_log_likelihood.push_back(ll / static_cast<double>(n));
    // M-step.
    for (std::size_t j = 0; j < J; ++j) {
      double nk = 0;
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        nk += resp[i * J + j];
        m += resp[i * J + j] * points[i].cast<double>();
      }
      if (nk <= 0) {
        weight[j] = 0;
        continue;
      }
      m /= nk;
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d d = points[i].cast<double>() - m;
        s += resp[i * J + j] * d * d.transpose();
      }
      s /= nk;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s);
      const Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(covariance_floor_m2);
      mean[j] = m;
      cov[j] = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
      weight[j] = nk / static_cast<double>(n);
    }
  }
  for (std::size_t j = 0; j < J; ++j) {
    GaussianComponent c = initial[j];
    c.mean_W = mean[j].cast<float>();
    c.covariance = cov[j].cast<float>();
    c.support = static_cast<float>(weight[j] * static_cast<double>(n));
    result.components.push_back(c);
  }
  return result;
}

}  // namespace murmur::mapping::testing

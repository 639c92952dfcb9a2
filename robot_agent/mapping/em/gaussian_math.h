#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace murmur::mapping {

/// A covariance with its eigenvalues floored, its inverse and log-determinant (closed-form 3x3).
struct FlooredGaussian {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< m^2, symmetric positive-definite
  Eigen::Matrix3d precision = Eigen::Matrix3d::Identity();   ///< inverse of covariance, m^-2
  double log_det = 0.0;                                      ///< log |covariance|
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();        ///< principal axes (columns), ascending
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Ones();     ///< floored, ascending, m^2
};

/// log (2 pi)^{3/2}: the normaliser of a 3D Gaussian.
inline constexpr double kLog2Pi3Half = 2.7568155996140185;

/// Symmetrises sigma, clamps its eigenvalues to at least floor_m2 (> 0) and inverts it.
/// A non-finite input yields floor_m2 * I, so the result is always finite and positive-definite.
inline FlooredGaussian floorCovariance(const Eigen::Matrix3d& sigma, double floor_m2) {
  FlooredGaussian g;
  if (!sigma.allFinite()) {
    g.covariance = floor_m2 * Eigen::Matrix3d::Identity();
    g.precision = Eigen::Matrix3d::Identity() / floor_m2;
    g.log_det = 3.0 * std::log(floor_m2);
    g.eigenvalues = Eigen::Vector3d::Constant(floor_m2);
    return g;
  }
  const Eigen::Matrix3d sym = 0.5 * (sigma + sigma.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(sym);
  Eigen::Vector3d lambda = es.eigenvalues();
  Eigen::Matrix3d vecs = es.eigenvectors();
  if (!lambda.allFinite() || !vecs.allFinite()) {  // computeDirect can fail on extreme scales
    es.compute(sym);
    lambda = es.eigenvalues();
    vecs = es.eigenvectors();
  }
  for (int i = 0; i < 3; ++i) lambda[i] = std::max(lambda[i], floor_m2);
  g.covariance = vecs * lambda.asDiagonal() * vecs.transpose();
  g.covariance = 0.5 * (g.covariance + g.covariance.transpose());
  g.precision = vecs * lambda.cwiseInverse().asDiagonal() * vecs.transpose();
  g.precision = 0.5 * (g.precision + g.precision.transpose());
  g.log_det = std::log(lambda[0]) + std::log(lambda[1]) + std::log(lambda[2]);
  g.axes = vecs;
  g.eigenvalues = lambda;
  return g;
}

}  // namespace murmur::mapping

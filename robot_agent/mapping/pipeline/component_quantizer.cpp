#include "robot_agent/mapping/pipeline/component_quantizer.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "common/wire/map_wire.h"

namespace murmur::mapping::component_quantizer {
namespace {

// Positions of L's lower-triangle entries in wire order L00 L10 L11 L20 L21 L22.
constexpr std::array<std::pair<int, int>, 6> kLowerEntries{{{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}, {2, 2}}};

// Same criterion as GmmStore::isValid: float Cholesky succeeds with a positive diagonal.
bool positiveDefinite(const Eigen::Matrix3f& m) {
  const Eigen::LLT<Eigen::Matrix3f> llt(m);
  if (llt.info() != Eigen::Success) return false;
  return (llt.matrixL().toDenseMatrix().diagonal().array() > 0.0F).all();
}

double mismatch(const Eigen::Matrix3f& a, const Eigen::Matrix3f& b) {
  return (a.cast<double>() - b.cast<double>()).cwiseAbs().sum();
}

// A snapped covariance holds float(L L^T) for a half factor L. Re-deriving L from it in double
// can land one half step off where Sigma is ill-conditioned (L11 = sqrt(c11 - L10^2) cancels),
// so when the rounded factor is within float noise of reproducing `target`, try the neighbouring
// half values entry by entry until it reproduces it exactly (idempotent snapping).
void polish(const Eigen::Matrix3f& target, std::array<std::uint16_t, 6>& bits) {
  constexpr double kNearlySnappedRelative = 1e-5;
  constexpr int kPasses = 3;
  std::optional<Eigen::Matrix3f> rebuilt = decodeCholesky(bits);
  if (!rebuilt) return;
  double best = mismatch(*rebuilt, target);
  if (best == 0.0 || best > kNearlySnappedRelative * static_cast<double>(target.diagonal().maxCoeff())) return;
  for (int pass = 0; pass < kPasses && best > 0.0; ++pass) {
    for (std::size_t k = 0; k < bits.size() && best > 0.0; ++k) {
      for (const int step : {-1, 1}) {
        std::array<std::uint16_t, 6> trial = bits;
        trial[k] = static_cast<std::uint16_t>(trial[k] + step);
        const std::optional<Eigen::Matrix3f> m = decodeCholesky(trial);
        if (!m) continue;
        const double e = mismatch(*m, target);
        if (e < best) {
          best = e;
          bits = trial;
        }
      }
    }
  }
}

}  // namespace

std::optional<std::array<std::int16_t, 3>> encodeMeanMm(const Eigen::Vector3f& mean_W, const Eigen::Vector3f& origin_W) {
  std::array<std::int16_t, 3> mm{};
  for (int i = 0; i < 3; ++i) {
    const double offset_mm =
        std::round((static_cast<double>(mean_W[i]) - static_cast<double>(origin_W[i])) * 1000.0);
    if (!std::isfinite(offset_mm) || std::abs(offset_mm) > 32767.0) return std::nullopt;
    mm[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(offset_mm);
  }
  return mm;
}

Eigen::Vector3f decodeMeanMm(const std::array<std::int16_t, 3>& mean_mm, const Eigen::Vector3f& origin_W) {
  Eigen::Vector3f mean_W;
  for (int i = 0; i < 3; ++i) {  // one rounding, double to float
    mean_W[i] = static_cast<float>(static_cast<double>(origin_W[i]) +
                                   static_cast<double>(mean_mm[static_cast<std::size_t>(i)]) / 1000.0);
  }
  return mean_W;
}

std::optional<std::array<std::uint16_t, 6>> encodeCholesky(const Eigen::Matrix3f& covariance) {
  if (!covariance.allFinite()) return std::nullopt;
  const Eigen::Matrix3d c = covariance.cast<double>();
  const Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (c + c.transpose()));
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Matrix3d L = llt.matrixL();
  if (!(L.diagonal().array() > 0.0).all()) return std::nullopt;
  std::array<std::uint16_t, 6> bits{};
  for (std::size_t k = 0; k < kLowerEntries.size(); ++k) {
    bits[k] = wire::encodeHalf(static_cast<float>(L(kLowerEntries[k].first, kLowerEntries[k].second)));
  }
  if (!decodeCholesky(bits)) return std::nullopt;
  polish(covariance, bits);
  return bits;
}

std::optional<Eigen::Matrix3f> decodeCholesky(const std::array<std::uint16_t, 6>& chol_f16) {
  Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < kLowerEntries.size(); ++k) {
    const float v = wire::decodeHalf(chol_f16[k]);
    if (!std::isfinite(v)) return std::nullopt;
    L(kLowerEntries[k].first, kLowerEntries[k].second) = static_cast<double>(v);
  }
  const Eigen::Matrix3d c = L * L.transpose();
  Eigen::Matrix3f covariance;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j <= i; ++j) {
      covariance(i, j) = static_cast<float>(c(i, j));
      covariance(j, i) = covariance(i, j);
    }
  }
  if (!covariance.allFinite() || !positiveDefinite(covariance)) return std::nullopt;
  return covariance;
}

std::optional<WireComponent> toWire(const GaussianComponent& component, const Eigen::Vector3f& origin_W) {
  if (!std::isfinite(component.support) || component.support < 0.0F || !origin_W.allFinite()) return std::nullopt;
  const auto mm = encodeMeanMm(component.mean_W, origin_W);
  if (!mm) return std::nullopt;
  const auto chol = encodeCholesky(component.covariance);
  if (!chol) return std::nullopt;
  WireComponent w;
  w.counter = component.id.counter();
  w.support = component.support;
  w.mean_mm = *mm;
  w.chol_f16 = *chol;
  w.in_range = component.in_range;
  return w;
}

std::optional<GaussianComponent> fromWire(const WireComponent& wire, const Eigen::Vector3f& origin_W, ComponentId id) {
  if (!std::isfinite(wire.support) || wire.support < 0.0F || !origin_W.allFinite()) return std::nullopt;
  const auto covariance = decodeCholesky(wire.chol_f16);
  if (!covariance) return std::nullopt;
  GaussianComponent c;
  c.id = id;
  c.support = wire.support;
  c.origin_W = origin_W;
  c.mean_W = decodeMeanMm(wire.mean_mm, origin_W);
  c.covariance = *covariance;
  c.in_range = wire.in_range;
  if (!c.mean_W.allFinite()) return std::nullopt;
  return c;
}

namespace {

std::optional<GaussianComponent> snapOnce(const GaussianComponent& component) {
  const auto wire = toWire(component, component.origin_W);
  if (!wire) return std::nullopt;
  return fromWire(*wire, component.origin_W, component.id);
}

bool sameBits(const GaussianComponent& a, const GaussianComponent& b) {
  return a.support == b.support && a.in_range == b.in_range && a.mean_W == b.mean_W && a.covariance == b.covariance &&
         a.origin_W == b.origin_W;
}

}  // namespace

std::optional<GaussianComponent> snap(const GaussianComponent& component) {
  // One round trip is usually a fixed point; for very thin components the factor re-derived
  // from float(L L^T) can land one half step off (polish does not always find it), and then a
  // teammate decodes a covariance one ulp away from the owner's. Iterate to a fixed point;
  // components that do not reach one are not representable.
  constexpr int kMaxRounds = 4;
  std::optional<GaussianComponent> s = snapOnce(component);
  for (int round = 0; s && round < kMaxRounds; ++round) {
    std::optional<GaussianComponent> again = snapOnce(*s);
    if (!again) return std::nullopt;
    if (sameBits(*again, *s)) return s;
    s = std::move(again);
  }
  return std::nullopt;
}

}  // namespace murmur::mapping::component_quantizer

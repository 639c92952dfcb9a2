#include "robot_agent/sharing/store_digest.h"

#include <cstring>

#include "common/geometry/splitmix64.h"
namespace murmur::sharing {
namespace {

// Cheap and well spread; the order of the fields is part of the hash.
constexpr std::uint64_t mix(std::uint64_t h, std::uint64_t v) { return geometry::hashCombine(h, v); }

std::uint64_t bits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

std::uint64_t shape(std::uint64_t h, const mapping::GaussianComponent& c) {
  for (int i = 0; i < 3; ++i) h = mix(h, bits(c.mean_W[i]));
  for (int i = 0; i < 3; ++i) h = mix(h, bits(c.origin_W[i]));
  for (int r = 0; r < 3; ++r)
    for (int col = r; col < 3; ++col) h = mix(h, bits(c.covariance(r, col)));
  return mix(h, c.in_range ? 1 : 0);
}

}  // namespace

std::uint64_t StoreDigest::hashOf(const mapping::GaussianComponent& c) {
  return shape(mix(mix(0, c.id.value), bits(c.support)), c);
}

std::uint64_t StoreDigest::shapeHashOf(const mapping::GaussianComponent& c) {
  return shape(mix(0x5eed, c.id.value), c);
}

std::uint64_t StoreDigest::contributionHash(mapping::ComponentId id, std::uint16_t robot, float value) {
  return mix(mix(mix(0xc0de, id.value), robot), bits(value));
}

}  // namespace murmur::sharing

#pragma once

#include <cstdint>

namespace murmur::geometry {

/// splitmix64's increment (2^64 / golden ratio, odd).
inline constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

/// splitmix64's output function (Steele, Lea and Flood 2014): a bijective, well-spread mix of
/// 64 bits (also a hash finaliser for sequential keys).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// One splitmix64 step: advances `state` by the golden gamma and returns the next 64 bits.
constexpr std::uint64_t splitmix64(std::uint64_t& state) { return mix64(state += kGoldenGamma); }

/// Folds `value` into the running hash `h` (boost's hash_combine, then mix64): order-dependent.
constexpr std::uint64_t hashCombine(std::uint64_t h, std::uint64_t value) {
  return mix64(h ^ (value + kGoldenGamma + (h << 6) + (h >> 2)));
}

/// The one seeded generator: splitmix64 with uniform draws. Tiny, portable and fully specified,
/// so that what it drives (generated worlds, start poses, sampled beams) is bit-identical on
/// every platform (std distributions are not). Not thread-safe.
class SplitMix64 {
 public:
  /// A stream fully determined by `seed`.
  explicit constexpr SplitMix64(std::uint64_t seed) : state_(seed) {}
  /// Next 64 random bits.
  constexpr std::uint64_t next() { return splitmix64(state_); }
  /// Uniform in [0, 1) with 53 random bits.
  constexpr double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// True with probability p.
  constexpr bool chance(double p) { return unit() < p; }
  /// Uniform integer in [0, n) (modulo: a bias of n / 2^64); n > 0.
  constexpr std::uint64_t below(std::uint64_t n) { return next() % n; }

 private:
  std::uint64_t state_;
};

}  // namespace murmur::geometry

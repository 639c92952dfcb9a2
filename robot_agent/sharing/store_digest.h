#pragma once

#include <cstdint>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::sharing {

/// Order-independent digest of a set of records (components, or support contributions),
/// published in telemetry so that convergence can be checked from outside (issue: map
/// digest). Two sets are equal (up to hash collisions) exactly when count and value agree.
/// A sum of per-record hashes mod 2^64: adding then removing a record restores the digest, so
/// it is kept incrementally, O(1) per change.
class StoreDigest {
 public:
  /// Adds a component with its current total support.
  void add(const mapping::GaussianComponent& component) { addHash(hashOf(component)); }
  /// Removes a component previously added with exactly these values.
  void remove(const mapping::GaussianComponent& component) { removeHash(hashOf(component)); }
  /// Adds one record by its hash.
  void addHash(std::uint64_t hash) {
    sum_ += hash;
    ++count_;
  }
  /// Removes one record previously added with this hash.
  void removeHash(std::uint64_t hash) {
    sum_ -= hash;
    --count_;
  }
  /// Replaces one record's hash by another (a support that changed).
  void replaceHash(std::uint64_t old_hash, std::uint64_t new_hash) { sum_ += new_hash - old_hash; }
  /// A digest as reported by someone else (count, value).
  static StoreDigest fromParts(std::uint64_t count, std::uint64_t value) {
    StoreDigest d;
    d.count_ = count;
    d.sum_ = value;
    return d;
  }
  std::uint64_t value() const { return sum_; }
  std::uint64_t count() const { return count_; }
  friend bool operator==(const StoreDigest& a, const StoreDigest& b) { return a.sum_ == b.sum_ && a.count_ == b.count_; }

  /// Hash of one component's id, support bits and parameter bits.
  static std::uint64_t hashOf(const mapping::GaussianComponent& component);
  /// Hash of one component's id and parameter bits, without its support (which teammates raise).
  static std::uint64_t shapeHashOf(const mapping::GaussianComponent& component);
  /// Hash of one support contribution (component, contributing robot, absolute value bits).
  static std::uint64_t contributionHash(mapping::ComponentId id, std::uint16_t robot, float value);

 private:
  std::uint64_t sum_ = 0;    ///< sum of hashes mod 2^64: commutative, invertible
  std::uint64_t count_ = 0;
};

}  // namespace murmur::sharing

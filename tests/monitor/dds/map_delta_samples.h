#pragma once

#include <cstdint>
#include <vector>

#include "idl/map_delta.h"

namespace murmur::monitor::testing {

/// What a test MapDelta carries.
struct DeltaShape {
  int origins = 0;
  int components = 0;
  std::vector<int> batch_updates;  ///< support updates in each batch
};

/// A MapDelta of robot `robot` with the given shape (field values arbitrary but valid).
inline msg::MapDelta makeMapDelta(std::uint16_t robot, std::uint32_t seq, const DeltaShape& shape) {
  msg::MapDelta d;
  d.robot(robot);
  d.incarnation(1);
  d.seq(seq);
  d.stamp_ns(1000000ULL * seq);
  for (int i = 0; i < shape.origins; ++i) {
    msg::Vec3f o;
    o.x(static_cast<float>(i));
    o.y(1.0F);
    o.z(1.5F);
    d.origins().push_back(o);
  }
  for (int i = 0; i < shape.components; ++i) {
    msg::GmmComponent c;
    c.counter(seq * 1000U + static_cast<std::uint32_t>(i));
    c.support(12.5F);
    c.mean_mm({100, -200, 300});
    c.chol_f16({0x3800, 0, 0x3800, 0, 0, 0x3800});  // 0.5 on the diagonal
    c.origin(0);
    c.flags(1);
    d.added().push_back(c);
  }
  std::uint16_t owner = 1;
  for (int n : shape.batch_updates) {
    msg::SupportBatch b;
    b.owner_robot(++owner);
    b.owner_incarnation(1);
    for (int u = 0; u < n; ++u) {
      msg::SupportUpdate up;
      up.counter(static_cast<std::uint32_t>(u));
      up.support(3.0F);
      b.updates().push_back(up);
    }
    d.support_batches().push_back(b);
  }
  return d;
}

/// Analytic CDR sizes (idl/map_delta.idl; every member's size is a multiple of 4 from offset
/// 24 on, so no padding depends on the counts): encapsulation 4, header 22 + 2 padding, then
/// origins 4 + 12 o, added 4 + 28 c, support_batches 4 + sum(4 + 4 + 8 u).
struct ExpectedBytes {
  std::uint32_t total;
  std::uint32_t components;
  std::uint32_t supports;
};

/// The split documented in docs/monitor.md, from the shape alone.
inline ExpectedBytes expectedBytes(const DeltaShape& shape) {
  std::uint32_t batches = 4;
  for (int n : shape.batch_updates) batches += 8U + 8U * static_cast<std::uint32_t>(n);
  const std::uint32_t rest = 4U + 24U + 4U + 12U * static_cast<std::uint32_t>(shape.origins) + 4U +
                             28U * static_cast<std::uint32_t>(shape.components);
  const std::uint32_t total = rest + batches;
  if (shape.components == 0) return {total, 0, total};
  if (shape.batch_updates.empty()) return {total, total, 0};
  return {total, rest, batches};
}

}  // namespace murmur::monitor::testing

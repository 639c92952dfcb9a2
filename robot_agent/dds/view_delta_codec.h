#pragma once

#include <optional>

#include "idl/view_delta.h"
#include "robot_agent/planning/view_library.h"

namespace murmur::robot_agent {

/// Converts between the view library's deltas and idl/view_delta.idl (gains travel in bits).
class ViewDeltaCodec {
 public:
  static msg::ViewDelta encode(const planning::ViewLibraryDelta& delta);
  /// Decodes a teammate's delta; views with non-finite fields are dropped and counted in
  /// `rejected`. Never throws.
  static planning::ViewLibraryDelta decode(const msg::ViewDelta& message, std::uint32_t& rejected);
};

}  // namespace murmur::robot_agent

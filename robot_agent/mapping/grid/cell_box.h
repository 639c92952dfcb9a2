#pragma once

#include "common/geometry/cell_box.h"

namespace murmur::mapping {

/// The one cell box (common/geometry); this name goes once its last user moved.
using CellBox = geometry::CellBox;

}  // namespace murmur::mapping

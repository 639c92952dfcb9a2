#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "deploy/map_safety/map_safety.h"

namespace murmur::map_safety {

/// The report as the `map_safety` tool prints it (docs/usage.md, "How safe a saved map is"):
/// the store, the world's solids, one object per box (clearances only for the request's at_W
/// boxes, listed cells only when asked for), the blamed cells and the total.
nlohmann::json reportJson(const Report& report, const MapSafety& safety, std::size_t components_left_out, int list);

}  // namespace murmur::map_safety

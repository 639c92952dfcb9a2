#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "common/config/config_issues.h"
#include "world_sim/scene/procedural_office.h"
#include "world_sim/scene/procedural_tunnels.h"
#include "world_sim/scene/procedural_warehouse.h"
#include "world_sim/scene/world.h"

namespace murmur::scene {

/// Where a world comes from: the procedural warehouse, office or tunnels, or a file.
enum class WorldKind { kProcedural, kOffice, kTunnels, kSdf, kMesh };

/// YAML spellings of WorldKind.
constexpr std::array<std::pair<WorldKind, const char*>, 5> enumNames(WorldKind) {
  return {{{WorldKind::kProcedural, "procedural"},
           {WorldKind::kOffice, "office"},
           {WorldKind::kTunnels, "tunnels"},
           {WorldKind::kSdf, "sdf"},
           {WorldKind::kMesh, "mesh"}}};
}

/// Which world to load. The default is the procedural warehouse (no files needed).
struct WorldConfig {
  WorldKind kind = WorldKind::kProcedural;
  std::string path;                      ///< .world/.sdf file (kSdf) or mesh file (kMesh)
  std::vector<std::string> model_paths;  ///< searched for model://NAME (kSdf)
  ProceduralWarehouse::Config procedural;  ///< kProcedural
  ProceduralOffice::Config office;         ///< kOffice
  ProceduralTunnels::Config tunnels;       ///< kTunnels

  template <class V>
  void visitFields(V& v) {
    v("kind", kind);
    v("path", path);
    v("model_paths", model_paths);
    v("procedural", procedural);
    v("office", office);
    v("tunnels", tunnels);
  }
  void validate(murmur::config::Issues& issues) const;
  /// The same config with `path` and every model path passed through `resolve` (e.g. the
  /// scenario's "relative to the scenario file" rule).
  template <class Resolve>
  WorldConfig resolved(const Resolve& resolve) const {
    WorldConfig out = *this;
    out.path = resolve(path);
    for (std::string& dir : out.model_paths) dir = resolve(dir);
    return out;
  }
};

/// Loads the configured world. Throws WorldLoadError (message names the file and the model).
World loadWorld(const WorldConfig& config);

/// Guesses the kind from a path: .world/.sdf is kSdf, "" or "procedural" kProcedural, "office"
/// kOffice, "tunnels" kTunnels, anything else kMesh.
WorldConfig worldConfigFromPath(const std::string& path);

}  // namespace murmur::scene

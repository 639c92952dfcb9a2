#include "world_sim/scene/world_config.h"

#include <filesystem>

#include "world_sim/scene/mesh_file_loader.h"
#include "world_sim/scene/sdf_world_loader.h"

namespace murmur::scene {

void WorldConfig::validate(murmur::config::Issues& issues) const {
  const bool file = kind == WorldKind::kSdf || kind == WorldKind::kMesh;
  issues.check(!file || !path.empty(), "path", "required for sdf and mesh worlds");
  if (kind == WorldKind::kProcedural) issues.nested("procedural", procedural);
  if (kind == WorldKind::kOffice) issues.nested("office", office);
  if (kind == WorldKind::kTunnels) issues.nested("tunnels", tunnels);
}

World loadWorld(const WorldConfig& config) {
  murmur::config::Issues issues;
  config.validate(issues);
  if (!issues.empty()) {
    throw WorldLoadError("invalid world config: " + issues.all().front().key + " " + issues.all().front().reason);
  }
  switch (config.kind) {
    case WorldKind::kProcedural:
      return ProceduralWarehouse(config.procedural).generate();
    case WorldKind::kOffice:
      return ProceduralOffice(config.office).generate();
    case WorldKind::kTunnels:
      return ProceduralTunnels(config.tunnels).generate();
    case WorldKind::kSdf: {
      SdfWorldLoader::Config loader;
      loader.model_paths = config.model_paths;
      return SdfWorldLoader(loader).load(config.path);
    }
    case WorldKind::kMesh: {
      World world;
      ModelPlacement placement;
      placement.name = std::filesystem::path(config.path).stem().string();
      placement.source = config.path;
      world.addModel(placement, loadMeshFile(config.path));
      return world;
    }
  }
  throw WorldLoadError("unknown world kind");
}

WorldConfig worldConfigFromPath(const std::string& path) {
  WorldConfig config;
  if (path.empty() || path == "procedural") return config;
  if (path == "office" || path == "tunnels") {
    config.kind = path == "office" ? WorldKind::kOffice : WorldKind::kTunnels;
    return config;
  }
  const std::string ext = std::filesystem::path(path).extension().string();
  config.kind = (ext == ".world" || ext == ".sdf") ? WorldKind::kSdf : WorldKind::kMesh;
  config.path = path;
  return config;
}

}  // namespace murmur::scene

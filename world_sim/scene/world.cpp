#include "world_sim/scene/world.h"

namespace murmur::scene {

void World::addModel(ModelPlacement placement, const TriangleMesh& triangles_W) {
  placement.first_triangle = mesh.triangleCount();
  placement.triangle_count = triangles_W.triangleCount();
  mesh.append(triangles_W);
  models.push_back(std::move(placement));
  bounds_W.extend(triangles_W.bounds());
}

void World::addGenerated(std::string name, std::string source, const TriangleMesh& triangles_W) {
  ModelPlacement placement;
  placement.name = std::move(name);
  placement.source = std::move(source);
  addModel(std::move(placement), triangles_W);
}

}  // namespace murmur::scene

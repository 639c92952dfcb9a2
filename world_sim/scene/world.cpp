#include "world_sim/scene/world.h"

namespace murmur::scene {

void World::addModel(ModelPlacement placement, const TriangleMesh& triangles_W) {
  placement.first_triangle = mesh.triangleCount();
  placement.triangle_count = triangles_W.triangleCount();
  mesh.append(triangles_W);
  models.push_back(std::move(placement));
  bounds_W.extend(triangles_W.bounds());
}

}  // namespace murmur::scene

#pragma once

#include <Eigen/Core>

#include "world_sim/scene/triangle_mesh.h"

namespace murmur::scene {

/// Axis-aligned box of full extents size_m centred on the origin (12 triangles, outward winding).
TriangleMesh makeBox(const Eigen::Vector3d& size_m);
/// Axis-aligned box spanning the corners lo_W and hi_W (12 triangles, outward winding).
TriangleMesh makeBoxBetween(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W);
/// Cylinder along z centred on the origin, `segments` facets around, with caps.
TriangleMesh makeCylinder(double radius_m, double length_m, int segments = 24);
/// UV sphere centred on the origin.
TriangleMesh makeSphere(double radius_m, int rings = 12, int segments = 24);
/// Finite plane through the origin with the given normal and extents (2 triangles, two-sided use).
TriangleMesh makePlane(const Eigen::Vector3d& normal, const Eigen::Vector2d& size_m);

}  // namespace murmur::scene

#pragma once

#include <string>

#include "world_sim/scene/triangle_mesh.h"

namespace murmur::scene {

/// Loads all triangles of a mesh file (Collada, OBJ, STL, PLY, anything assimp reads) in the
/// file's own frame, metres. Node transforms and Collada <unit> are applied; the Collada
/// <up_axis> is ignored, as Gazebo does. assimp runs in a forked child process, so a file that
/// crashes it (Debian's 5.2 has such bugs) is an error, not a crash. Throws WorldLoadError
/// naming the file on failure.
TriangleMesh loadMeshFile(const std::string& path);

}  // namespace murmur::scene

#include "world_sim/scene/mesh_file_loader.h"

#include <filesystem>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "world_sim/scene/world.h"

namespace murmur::scene {
namespace {

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return out;
}

void appendNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent, TriangleMesh& out) {
  const Eigen::Matrix4d T = parent * toEigen(node.mTransformation);
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    const auto offset = static_cast<std::uint32_t>(out.vertexCount());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      out.addVertex((T * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      if (face.mIndices[0] >= mesh.mNumVertices || face.mIndices[1] >= mesh.mNumVertices ||
          face.mIndices[2] >= mesh.mNumVertices)
        continue;  // a malformed file: never index past the mesh's vertices
      out.addTriangle(offset + face.mIndices[0], offset + face.mIndices[1], offset + face.mIndices[2]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) appendNode(scene, *node.mChildren[c], T, out);
}

}  // namespace

TriangleMesh loadMeshFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw WorldLoadError("mesh file not found: " + path);
  Assimp::Importer importer;
  // Gazebo ignores <up_axis> (meshes are taken as Z-up whatever they say); assimp would
  // otherwise rotate Z_UP files into its Y-up convention. <unit meter> stays applied.
  // ValidateDataStructure refuses malformed imports before the other steps run: Debian's
  // assimp aborts on an assertion in Triangulate otherwise (found by fuzzing, OFF file).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                aiProcess_SortByPType | aiProcess_FindDegenerates);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw WorldLoadError("cannot read mesh file " + path + ": " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  appendNode(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), mesh);
  if (mesh.triangleCount() == 0) throw WorldLoadError("mesh file has no triangles: " + path);
  return mesh;
}

}  // namespace murmur::scene

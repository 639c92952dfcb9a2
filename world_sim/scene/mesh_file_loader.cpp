#include "world_sim/scene/mesh_file_loader.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <string_view>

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

TriangleMesh loadHere(const std::string& path) {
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

// What the loading child sends back: status byte 0, then the vertex and index counts and
// arrays; or status 1, then the error message.
bool writeAll(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void sendResult(int fd, const std::string& path) {
  // Default dispositions: a fault inside assimp kills this child with its signal instead of
  // reaching handlers inherited from the parent (sanitizers, libFuzzer).
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
  try {
    const TriangleMesh mesh = loadHere(path);
    const std::uint8_t ok = 0;
    const std::uint64_t counts[2] = {mesh.vertices.size(), mesh.indices.size()};
    if (writeAll(fd, &ok, 1) && writeAll(fd, counts, sizeof counts) &&
        writeAll(fd, mesh.vertices.data(), mesh.vertices.size() * sizeof(float)))
      writeAll(fd, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
  } catch (const std::exception& e) {
    const std::uint8_t failed = 1;
    if (writeAll(fd, &failed, 1)) writeAll(fd, e.what(), std::strlen(e.what()));
  }
}

TriangleMesh decodeResult(std::string_view bytes, const std::string& path) {
  if (bytes.empty()) throw WorldLoadError("mesh loader sent nothing for " + path);
  if (bytes[0] == 1) throw WorldLoadError(std::string(bytes.substr(1)));
  std::uint64_t counts[2] = {0, 0};
  if (bytes.size() < 1 + sizeof counts) throw WorldLoadError("mesh loader sent a truncated result for " + path);
  std::memcpy(counts, bytes.data() + 1, sizeof counts);
  const std::size_t need = 1 + sizeof counts + counts[0] * sizeof(float) + counts[1] * sizeof(std::uint32_t);
  if (counts[0] % 3 != 0 || counts[1] % 3 != 0 || bytes.size() != need)
    throw WorldLoadError("mesh loader sent a malformed result for " + path);
  TriangleMesh mesh;
  mesh.vertices.resize(counts[0]);
  mesh.indices.resize(counts[1]);
  const char* p = bytes.data() + 1 + sizeof counts;
  std::memcpy(mesh.vertices.data(), p, counts[0] * sizeof(float));
  std::memcpy(mesh.indices.data(), p + counts[0] * sizeof(float), counts[1] * sizeof(std::uint32_t));
  return mesh;
}

}  // namespace

TriangleMesh loadMeshFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw WorldLoadError("mesh file not found: " + path);
  // assimp runs in a child process: Debian's libassimp 5.2 dereferences null on some malformed
  // Collada files (found by fuzzing), and a corrupt mesh must give an error, not kill world_sim.
  int fds[2];
  if (::pipe(fds) != 0) throw WorldLoadError("cannot load mesh file " + path + ": pipe: " + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw WorldLoadError("cannot load mesh file " + path + ": fork: " + std::strerror(errno));
  }
  if (child == 0) {
    ::close(fds[0]);
    sendResult(fds[1], path);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string bytes;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw WorldLoadError("cannot read mesh file " + path + ": the importer crashed (signal " +
                         std::to_string(WTERMSIG(status)) + "); the file is malformed or unsupported");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw WorldLoadError("cannot read mesh file " + path + ": the importer failed (exit status " +
                         std::to_string(WEXITSTATUS(status)) + ")");
  return decodeResult(bytes, path);
}

}  // namespace murmur::scene

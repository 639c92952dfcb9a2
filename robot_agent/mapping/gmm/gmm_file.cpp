#include "robot_agent/mapping/gmm/gmm_file.h"

#include <fstream>
#include <iterator>
#include <unordered_set>
#include <vector>

#include "robot_agent/mapping/gmm/gmm_codec.h"

namespace murmur::mapping {
namespace {

std::vector<GaussianComponent> sortedComponents(const GmmStore& store) {
  std::vector<GaussianComponent> out;
  out.reserve(store.size());
  for (const GmmStore::Entry* e : store.all()) out.push_back(e->component);
  return out;
}

GmmFile::Result writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes, std::size_t count) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return {false, "cannot open " + path + " for writing", 0};
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) return {false, "write to " + path + " failed", 0};
  return {true, "", count};
}

}  // namespace

GmmFile::Result GmmFile::save(const std::string& path, const GmmStore& store) {
  const std::vector<GaussianComponent> components = sortedComponents(store);
  return writeBytes(path, gmm_codec::encode(components), components.size());
}

GmmFile::Result GmmFile::writePly(const std::string& path, const GmmStore& store) {
  const std::vector<GaussianComponent> components = sortedComponents(store);
  return writeBytes(path, gmm_codec::encodePly(components), components.size());
}

GmmFile::Result GmmFile::load(const std::string& path, GmmStore& store) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {false, "cannot open " + path, 0};
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return {false, "read of " + path + " failed", 0};
  const gmm_codec::DecodeResult decoded = gmm_codec::decode(bytes);
  if (!decoded.ok()) return {false, path + ": " + decoded.message, 0};
  std::unordered_set<ComponentId> seen;
  for (const GaussianComponent& c : decoded.components) {
    if (store.find(c.id) != nullptr || !seen.insert(c.id).second) {
      return {false, path + ": duplicate component id " + std::to_string(c.id.value), 0};
    }
  }
  for (const GaussianComponent& c : decoded.components) store.insert(c);  // decoded: valid and unique
  return {true, "", decoded.components.size()};
}

}  // namespace murmur::mapping

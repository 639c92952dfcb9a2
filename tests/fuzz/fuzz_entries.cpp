#include "tests/fuzz/fuzz_entries.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <unordered_set>

#include <Eigen/Core>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "common/config/config_error.h"
#include "common/config/scenario_document.h"
#include "common/dds/dds_config.h"
#include "common/dds/depth_frame_conversion.h"
#include "idl/clockPubSubTypes.h"
#include "idl/depth_framePubSubTypes.h"
#include "idl/map_deltaPubSubTypes.h"
#include "idl/point_deltaPubSubTypes.h"
#include "idl/telemetryPubSubTypes.h"
#include "idl/trajectory_cmdPubSubTypes.h"
#include "idl/view_deltaPubSubTypes.h"
#include "robot_agent/dds/map_delta_codec.h"
#include "robot_agent/dds/view_delta_codec.h"
#include "robot_agent/sharing/store_checkpoint.h"
#include "robot_agent/sharing/team_map_merger.h"
#include "world_sim/scene/mesh_file_loader.h"
#include "world_sim/scene/sdf_world_loader.h"
#include "world_sim/scene/world.h"
#include "world_sim/scene/world_config.h"

namespace murmur::fuzz {
namespace {

/// Deserializes `size` bytes as a CDR payload (encapsulation header first, as on the wire).
template <class PubSub, class Message>
bool fromCdr(const std::uint8_t* data, std::size_t size, Message& out) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size + 1));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &out);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    // Finding (docs/security.md): the generated deserialize catches only NotEnoughMemory, so
    // a bad encapsulation header (every type) or a bool byte other than 0/1 (Clock) throws
    // BadParamException out of it. dds::TypedReader catches every exception of a take and
    // counts it, so this mirrors production; the fuzzer goes on past it.
    return false;
  }
}

template <class PubSub, class Message>
void cdrOnly(const std::uint8_t* data, std::size_t size) {
  Message m;
  (void)fromCdr<PubSub>(data, size, m);
}

void mapDelta(const std::uint8_t* data, std::size_t size) {
  msg::MapDelta m;
  if (!fromCdr<msg::MapDeltaPubSubType>(data, size, m)) return;
  const robot_agent::DecodedDelta decoded = robot_agent::MapDeltaCodec::decode(m);
  // What the robot does next: validate and merge into its team map (robot 1 of 8).
  sharing::TeamMapMerger merger(sharing::TeamMapMerger::Config{}, 1, 8);
  std::unordered_set<mapping::ComponentId> known;
  const sharing::MergeResult first = merger.merge(decoded.delta, [&known](mapping::ComponentId id) { return known.count(id) > 0; });
  for (const auto& c : first.new_components) known.insert(c.id);
  // A retransmission must be harmless too.
  (void)merger.merge(decoded.delta, [&known](mapping::ComponentId id) { return known.count(id) > 0; });
}

void viewDelta(const std::uint8_t* data, std::size_t size) {
  msg::ViewDelta m;
  if (!fromCdr<msg::ViewDeltaPubSubType>(data, size, m)) return;
  std::uint32_t rejected = 0;
  (void)robot_agent::ViewDeltaCodec::decode(m, rejected);
}

void depthFrame(const std::uint8_t* data, std::size_t size) {
  msg::DepthFrame m;
  if (!fromCdr<msg::DepthFramePubSubType>(data, size, m)) return;
  (void)dds::toSensorFrame(std::move(m));
}

/// A config with every field kind the YAML reader supports.
struct AllKinds {
  enum class Mode { kA, kB };
  struct Inner {
    double x = 1.0;
    std::vector<int> ids{1, 2};
    template <class V>
    void visitFields(V& v) {
      v("x", x);
      v("ids", ids);
    }
    void validate(config::Issues& issues) const { issues.check(x > 0.0, "x", "must be > 0"); }
  };
  bool flag = false;
  int count = 3;
  std::uint16_t small = 7;
  float ratio = 0.5F;
  std::string name = "n";
  std::vector<std::string> names{"a"};
  std::vector<double> values{1.0};
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Mode mode = Mode::kA;
  Inner inner;
  std::vector<Inner> list;
  template <class V>
  void visitFields(V& v) {
    v("flag", flag);
    v("count", count);
    v("small", small);
    v("ratio", ratio);
    v("name", name);
    v("names", names);
    v("values", values);
    v("point", point);
    v("mode", mode);
    v("inner", inner);
  }
  void validate(config::Issues& issues) const { issues.nested("inner", inner); }
};
constexpr std::array<std::pair<AllKinds::Mode, const char*>, 2> enumNames(AllKinds::Mode) {
  return {{{AllKinds::Mode::kA, "a"}, {AllKinds::Mode::kB, "b"}}};
}

/// Reads three sections from a scenario: the team's DDS settings, the world and a catch-all.
struct FuzzScenario {
  dds::DdsConfig dds;
  scene::WorldConfig world;
  AllKinds robot;
  template <class V>
  void visitFields(V& v) {
    v("dds", dds);
    v("world", world);
    v("robot", robot);
  }
  void validate(config::Issues& issues) const {
    issues.nested("dds", dds);
    issues.nested("robot", robot);
  }
};

void scenario(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const config::ScenarioDocument doc = config::ScenarioDocument::parse(text);
    FuzzScenario s;
    doc.read(s);
    (void)config::ScenarioDocument::effective(s);
  } catch (const config::ConfigError&) {
    // A refused scenario: the process reports it and exits 2.
  }
}

/// A private folder for files the loaders need on disk (they take paths, not bytes).
/// Removed with its files when the process exits.
class ScratchDir {
 public:
  ScratchDir() {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    path_ = base / ("murmur-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const std::filesystem::path& scratchDir() {
  static const ScratchDir dir;
  return dir.path();
}

std::filesystem::path writeScratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = scratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

void sdfWorld(const std::uint8_t* data, std::size_t size) {
  const auto path = writeScratch("fuzz.world", data, size);
  try {
    scene::SdfWorldLoader::Config config;
    config.model_paths = {scratchDir().string()};
    (void)scene::SdfWorldLoader(config).load(path.string());
  } catch (const scene::WorldLoadError&) {
  }
}

void meshFile(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the format assimp is asked to read (by extension, as in a scenario).
  static constexpr std::array<const char*, 5> kExtensions = {"obj", "stl", "ply", "dae", "off"};
  if (size == 0) return;
  const auto path = writeScratch(std::string("fuzz.") + kExtensions[data[0] % kExtensions.size()], data + 1, size - 1);
  try {
    (void)scene::loadMeshFile(path.string());
  } catch (const scene::WorldLoadError&) {
  }
}

void checkpoint(const std::uint8_t* data, std::size_t size) {
  const auto decoded = sharing::StoreCheckpoint::decode(std::string_view(reinterpret_cast<const char*>(data), size));
  if (decoded.status != sharing::StoreCheckpoint::Status::kOk) return;
  // What decodes must re-encode to the same bytes' meaning.
  const auto again = sharing::StoreCheckpoint::decode(sharing::StoreCheckpoint::encode(decoded.checkpoint));
  if (again.status != sharing::StoreCheckpoint::Status::kOk) __builtin_trap();
}

}  // namespace

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {"cdr_clock", &cdrOnly<msg::ClockPubSubType, msg::Clock>},
      {"cdr_ack", &cdrOnly<msg::AckPubSubType, msg::Ack>},
      {"cdr_depth_frame", &depthFrame},
      {"cdr_trajectory_cmd", &cdrOnly<msg::TrajectoryCmdPubSubType, msg::TrajectoryCmd>},
      {"cdr_map_delta", &mapDelta},
      {"cdr_view_delta", &viewDelta},
      {"cdr_point_delta", &cdrOnly<msg::PointDeltaPubSubType, msg::PointDelta>},
      {"cdr_telemetry", &cdrOnly<msg::TelemetryPubSubType, msg::Telemetry>},
      {"scenario_yaml", &scenario},
      {"sdf_world", &sdfWorld},
      {"mesh_file", &meshFile},
      {"store_checkpoint", &checkpoint},
  };
  return all;
}

EntryPoint findEntry(const std::string& name) {
  for (const Entry& e : entries())
    if (name == e.name) return e.run;
  return nullptr;
}

}  // namespace murmur::fuzz

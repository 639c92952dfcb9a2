#include "monitor/recording/run_recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "common/util/build_info.h"
#include "idl/idl_schemas.h"

namespace murmur::monitor {
namespace {

// foxglove.FrameTransform as a JSON schema (the fields Foxglove reads for a transform).
constexpr const char* kFrameTransformSchema = R"({
  "title": "foxglove.FrameTransform",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "parent_frame_id": {"type": "string"},
    "child_frame_id": {"type": "string"},
    "translation": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
    "rotation": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}
  }
})";

// foxglove.SceneUpdate as a JSON schema (the parts this recording writes: entities of spheres).
constexpr const char* kSceneUpdateSchema = R"({
  "title": "foxglove.SceneUpdate",
  "type": "object",
  "properties": {
    "deletions": {"type": "array"},
    "entities": {"type": "array", "items": {"type": "object", "properties": {
      "timestamp": {"type": "object"}, "frame_id": {"type": "string"}, "id": {"type": "string"},
      "lifetime": {"type": "object"}, "frame_locked": {"type": "boolean"},
      "spheres": {"type": "array", "items": {"type": "object", "properties": {
        "pose": {"type": "object"}, "size": {"type": "object"}, "color": {"type": "object"}}}}}}}
  }
})";

/// A colour per robot (the dashboard's palette order).
nlohmann::json colourOf(int robot) {
  static constexpr double kPalette[][3] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                           {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5}};
  const auto& c = kPalette[static_cast<std::size_t>(std::max(0, robot - 1)) % 8];
  return {{"r", c[0]}, {"g", c[1]}, {"b", c[2]}, {"a", 0.6}};
}

nlohmann::json timestampOf(std::uint64_t t) {
  return {{"sec", t / 1'000'000'000ULL}, {"nsec", t % 1'000'000'000ULL}};
}

/// The IDL type a TEAM topic carries.
const char* typeNameOf(dds::Topic topic) {
  switch (topic) {
    case dds::Topic::kMapDelta: return "murmur::msg::MapDelta";
    case dds::Topic::kViewDelta: return "murmur::msg::ViewDelta";
    case dds::Topic::kPointDelta: return "murmur::msg::PointDelta";
    case dds::Topic::kTelemetry: return "murmur::msg::Telemetry";
    default: return "";
  }
}

std::uint64_t nanoseconds(double sim_s) { return static_cast<std::uint64_t>(std::llround(std::max(0.0, sim_s) * 1e9)); }

}  // namespace

void RunRecorder::Config::validate(config::Issues& issues) const {
  issues.check(max_mb > 0.0, "max_mb", "must be > 0");
  for (const std::string& kind : exclude)
    issues.check(kind == "map_delta" || kind == "view_delta" || kind == "point_delta" || kind == "telemetry" ||
                     kind == "poses" || kind == "map",
                 "exclude", "unknown kind '" + kind + "' (map_delta, view_delta, point_delta, telemetry, poses, map)");
  issues.check(ellipsoid_sigma > 0.0, "ellipsoid_sigma", "must be > 0");
}

RunRecorder::RunRecorder(const Config& config, std::ostream& out)
    : config_(config), writer_(out, util::versionLine("murmur monitor")) {}

bool RunRecorder::records(dds::Topic topic) const {
  const std::string kind = dds::topicLabel(topic);
  return !finished_ && std::find(config_.exclude.begin(), config_.exclude.end(), kind) == config_.exclude.end();
}

bool RunRecorder::admit(const std::string& kind) {
  if (finished_ || std::find(config_.exclude.begin(), config_.exclude.end(), kind) != config_.exclude.end()) return false;
  if (static_cast<double>(writer_.bytesIncludingOpenChunk()) >= config_.max_mb * 1e6) {
    ++over_budget_;
    return false;
  }
  return true;
}

std::uint16_t RunRecorder::teamChannel(dds::Topic topic) {
  if (const auto it = team_channels_.find(topic); it != team_channels_.end()) return it->second;
  const std::uint16_t schema =
      writer_.addSchema(typeNameOf(topic), "omgidl", std::string(idlSchemaText(dds::topicLabel(topic))));
  const std::uint16_t channel = writer_.addChannel(dds::topicName(topic), "cdr", schema);
  team_channels_.emplace(topic, channel);
  return channel;
}

void RunRecorder::teamSample(dds::Topic topic, double sim_s, std::span<const std::uint8_t> cdr) {
  if (!admit(dds::topicLabel(topic))) return;
  const std::uint64_t t = nanoseconds(sim_s);
  writer_.write(teamChannel(topic), t, t, cdr);
}

void RunRecorder::pose(int robot, double sim_s, const Eigen::Vector3d& p_W, double yaw_rad) {
  if (!admit("poses")) return;
  if (pose_schema_ == 0) pose_schema_ = writer_.addSchema("foxglove.FrameTransform", "jsonschema", kFrameTransformSchema);
  auto it = pose_channels_.find(robot);
  if (it == pose_channels_.end())
    it = pose_channels_
             .emplace(robot, writer_.addChannel("/robots/robot_" + std::to_string(robot) + "/pose", "json", pose_schema_))
             .first;
  const std::uint64_t t = nanoseconds(sim_s);
  char json[512];
  std::snprintf(json, sizeof json,
                R"({"timestamp":{"sec":%llu,"nsec":%llu},"parent_frame_id":"world","child_frame_id":"robot_%d",)"
                R"("translation":{"x":%.4f,"y":%.4f,"z":%.4f},"rotation":{"x":0,"y":0,"z":%.6f,"w":%.6f}})",
                static_cast<unsigned long long>(t / 1'000'000'000ULL), static_cast<unsigned long long>(t % 1'000'000'000ULL),
                robot, p_W.x(), p_W.y(), p_W.z(), std::sin(0.5 * yaw_rad), std::cos(0.5 * yaw_rad));
  writer_.write(it->second, t, json);
}

void RunRecorder::mapComponents(double sim_s, std::span<const MapEllipse> components) {
  nlohmann::json spheres = nlohmann::json::array();
  for (const MapEllipse& e : components) {
    if (!e.in_range && !config_.free_space_components) continue;
    const std::optional<Ellipsoid> solid = ellipsoidOf(e.cov_W, config_.ellipsoid_sigma);
    if (!solid) continue;
    const Eigen::Quaterniond& q = solid->rotation;
    const Eigen::Vector3d size = 2.0 * solid->semi_axes_m;  // a cube's size: the diameters
    spheres.push_back({{"pose",
                        {{"position", {{"x", e.mean_W.x()}, {"y", e.mean_W.y()}, {"z", e.mean_W.z()}}},
                         {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}}},
                       {"size", {{"x", size.x()}, {"y", size.y()}, {"z", size.z()}}},
                       {"color", colourOf(e.robot)}});
  }
  if (spheres.empty() || !admit("map")) return;
  if (!map_channel_open_) {
    map_channel_ = writer_.addChannel("/map/components", "json",
                                      writer_.addSchema("foxglove.SceneUpdate", "jsonschema", kSceneUpdateSchema));
    map_channel_open_ = true;
  }
  const std::uint64_t t = nanoseconds(sim_s);
  const nlohmann::json update = {
      {"deletions", nlohmann::json::array()},
      {"entities",
       {{{"timestamp", timestampOf(t)},
         {"frame_id", "world"},
         {"id", "components/" + std::to_string(map_entities_++)},
         {"lifetime", {{"sec", 0}, {"nsec", 0}}},  // kept for the whole run
         {"frame_locked", false},
         {"metadata", nlohmann::json::array()},
         {"spheres", std::move(spheres)}}}}};
  writer_.write(map_channel_, t, update.dump());
}

void RunRecorder::finish() {
  if (finished_) return;
  finished_ = true;
  writer_.finish();
}

}  // namespace murmur::monitor

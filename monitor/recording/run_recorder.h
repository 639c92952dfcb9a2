#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "common/dds/topics.h"
#include "common/recording/mcap_writer.h"
#include "monitor/team/team_map_view.h"

namespace murmur::monitor {

/// What the monitor overheard, as an MCAP recording (run.mcap, docs/monitor.md): every TEAM
/// sample as CDR under its DDS topic name with the message's IDL as an "omgidl" schema (Foxglove
/// decodes them), each robot's pose from its telemetry as a foxglove.FrameTransform (JSON, frame
/// "world" to "robot_K"), and the map's components as foxglove.SceneUpdate ellipsoids (JSON, one
/// entity per batch, kept for the whole run). Log times are simulated time. Past `max_bytes` it records no
/// more and counts what it left out; `exclude` names kinds never recorded. Pure: writes to the
/// stream it is given.
class RunRecorder {
 public:
  struct Config {
    bool enabled = true;  ///< write run.mcap in the run folder
    /// Stop recording past this many bytes (the file stays valid; what is left out is counted).
    double max_mb = 512.0;
    /// Kinds left out: topic labels ("map_delta", "view_delta", "point_delta", "telemetry"),
    /// "poses" and "map" (the ellipsoids).
    std::vector<std::string> exclude;
    /// The map's ellipsoids include the components fitted to no-return beams (free space);
    /// false: surface components only.
    bool free_space_components = false;
    double ellipsoid_sigma = 2.0;  ///< an ellipsoid's semi-axes are this many standard deviations

    template <class V>
    void visitFields(V& v) {
      v("enabled", enabled);
      v("max_mb", max_mb);
      v("exclude", exclude);
      v("free_space_components", free_space_components);
      v("ellipsoid_sigma", ellipsoid_sigma);
    }
    void validate(config::Issues& issues) const;
  };

  RunRecorder(const Config& config, std::ostream& out);

  /// True unless `topic`'s samples are excluded (the caller may skip serialising them).
  bool records(dds::Topic topic) const;
  /// One TEAM sample (CDR with its encapsulation header; it names its sender) of `topic` at sim_s.
  void teamSample(dds::Topic topic, double sim_s, std::span<const std::uint8_t> cdr);
  /// A robot's pose (position, yaw about z) at sim_s.
  void pose(int robot, double sim_s, const Eigen::Vector3d& p_W, double yaw_rad);
  /// Components the monitor decoded from map deltas at sim_s, as one SceneUpdate entity.
  void mapComponents(double sim_s, std::span<const MapEllipse> components);
  /// Ends the file (later samples are ignored).
  void finish();

  std::uint64_t bytes() const { return writer_.bytesWritten(); }
  std::uint64_t messages() const { return writer_.messageCount(); }
  /// Samples left out because the file reached max_mb.
  std::uint64_t overBudget() const { return over_budget_; }

 private:
  bool admit(const std::string& kind);
  std::uint16_t teamChannel(dds::Topic topic);

  Config config_;
  recording::McapWriter writer_;
  bool finished_ = false;
  std::map<dds::Topic, std::uint16_t> team_channels_;
  std::uint16_t pose_schema_ = 0;
  std::map<int, std::uint16_t> pose_channels_;
  std::uint16_t map_channel_ = 0;
  bool map_channel_open_ = false;
  std::uint64_t map_entities_ = 0;
  std::uint64_t over_budget_ = 0;
};

}  // namespace murmur::monitor

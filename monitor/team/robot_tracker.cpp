#include "monitor/team/robot_tracker.h"

#include <cstdio>

namespace murmur::monitor {

const char* const RobotTracker::kCsvHeader =
    "sim_s,robot,incarnation,tick,state,x_m,y_m,z_m,yaw_rad,components,own_components,views,"
    "local_entropy_bits,mapping_ms,planning_ms,frames,points_in,points_novel,components_created,"
    "map_delta_bytes,view_delta_bytes,telemetry_bytes,novel_points_bytes,raw_depth_bytes,rejected_messages,collisions\n";

void to_json(nlohmann::json& j, const RobotStatus& s) {
  j = {{"robot", s.robot},
       {"incarnation", s.incarnation},
       {"tick", s.tick},
       {"stamp_s", s.stamp_s},
       {"state", s.state},
       {"p_W", {s.p_W.x(), s.p_W.y(), s.p_W.z()}},
       {"yaw_rad", s.yaw_rad},
       {"components", s.components},
       {"own_components", s.own_components},
       {"views", s.views},
       {"local_entropy_bits", s.local_entropy_bits},
       {"mapping_ms", s.mapping_ms},
       {"planning_ms", s.planning_ms},
       {"frames", s.frames},
       {"points_in", s.points_in},
       {"points_novel", s.points_novel},
       {"components_created", s.components_created},
       {"map_delta_bytes", s.map_delta_bytes},
       {"view_delta_bytes", s.view_delta_bytes},
       {"telemetry_bytes", s.telemetry_bytes},
       {"novel_points_bytes", s.novel_points_bytes},
       {"raw_depth_bytes", s.raw_depth_bytes},
       {"rejected_messages", s.rejected_messages},
       {"collisions", s.collisions}};
}

bool RobotTracker::update(const RobotStatus& s) {
  if (csv_.empty()) csv_ = kCsvHeader;
  auto it = latest_.find(s.robot);
  if (it != latest_.end() && it->second.incarnation == s.incarnation && s.tick < it->second.tick) return false;
  latest_[s.robot] = s;
  std::deque<Eigen::Vector3d>& trail = trails_[s.robot];
  if (trail.empty() || (trail.back() - s.p_W).norm() >= config_.trail_min_step_m) {
    trail.push_back(s.p_W);
    while (trail.size() > config_.max_trail_points) trail.pop_front();
  }
  char row[640];
  std::snprintf(row, sizeof row,
                "%.3f,%d,%d,%u,%s,%.3f,%.3f,%.3f,%.4f,%u,%u,%u,%.1f,%.2f,%.2f,%llu,%llu,%llu,%llu,%llu,%llu,%llu,%llu,%llu,%u,%u\n",
                s.stamp_s, s.robot, s.incarnation, s.tick, s.state.c_str(), s.p_W.x(), s.p_W.y(), s.p_W.z(), s.yaw_rad,
                s.components, s.own_components, s.views, s.local_entropy_bits, s.mapping_ms, s.planning_ms,
                static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.points_in),
                static_cast<unsigned long long>(s.points_novel), static_cast<unsigned long long>(s.components_created),
                static_cast<unsigned long long>(s.map_delta_bytes), static_cast<unsigned long long>(s.view_delta_bytes),
                static_cast<unsigned long long>(s.telemetry_bytes), static_cast<unsigned long long>(s.novel_points_bytes),
                static_cast<unsigned long long>(s.raw_depth_bytes), s.rejected_messages, s.collisions);
  csv_ += row;
  return true;
}

std::vector<Eigen::Vector3d> RobotTracker::trail(int robot) const {
  auto it = trails_.find(robot);
  if (it == trails_.end()) return {};
  return {it->second.begin(), it->second.end()};
}

double RobotTracker::novelPointsBytesPerSimS(int robot) const {
  auto it = latest_.find(robot);
  if (it == latest_.end() || it->second.stamp_s <= 0.0) return 0.0;
  return static_cast<double>(it->second.novel_points_bytes) / it->second.stamp_s;
}

double RobotTracker::rawDepthBytesPerSimS(int robot) const {
  auto it = latest_.find(robot);
  if (it == latest_.end() || it->second.stamp_s <= 0.0) return 0.0;
  return static_cast<double>(it->second.raw_depth_bytes) / it->second.stamp_s;
}

}  // namespace murmur::monitor

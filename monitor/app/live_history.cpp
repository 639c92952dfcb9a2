#include "monitor/app/live_history.h"

#include <set>
#include <utility>

namespace murmur::monitor {

void LiveHistory::add(LivePoint point) {
  points_.push_back(std::move(point));
  if (points_.size() <= config_.max_points) return;
  std::vector<LivePoint> kept;
  kept.reserve(points_.size() / 2 + 1);
  for (std::size_t i = 0; i < points_.size(); i += 2) kept.push_back(std::move(points_[i]));
  if (points_.size() % 2 == 0) kept.push_back(std::move(points_.back()));  // always keep the newest
  points_ = std::move(kept);
}

nlohmann::json LiveHistory::json() const {
  std::map<int, std::set<std::string>> streams;
  for (const LivePoint& p : points_)
    for (const auto& [robot, kinds] : p.payload_bytes_per_s)
      for (const auto& [kind, rate] : kinds) streams[robot].insert(kind);
  nlohmann::json sim = nlohmann::json::array(), payload = nlohmann::json::array(), wire = nlohmann::json::array(),
                 novel = nlohmann::json::array(), raw = nlohmann::json::array();
  nlohmann::json rates = nlohmann::json::object();
  for (const auto& [robot, kinds] : streams)
    for (const std::string& kind : kinds) rates[std::to_string(robot)][kind] = nlohmann::json::array();
  for (const LivePoint& p : points_) {
    sim.push_back(p.sim_s);
    payload.push_back(p.payload_bytes);
    wire.push_back(p.wire_bytes >= 0.0 ? nlohmann::json(p.wire_bytes) : nlohmann::json(nullptr));
    novel.push_back(p.novel_points_bytes);
    raw.push_back(p.raw_depth_bytes);
    for (const auto& [robot, kinds] : streams) {
      auto r = p.payload_bytes_per_s.find(robot);
      for (const std::string& kind : kinds) {
        nlohmann::json value = nullptr;
        if (r != p.payload_bytes_per_s.end())
          if (auto k = r->second.find(kind); k != r->second.end()) value = k->second;
        rates[std::to_string(robot)][kind].push_back(value);
      }
    }
  }
  return {{"sim_s", sim},
          {"payload_bytes_per_s", rates},
          {"cumulative", {{"payload_bytes", payload}, {"wire_bytes", wire}, {"novel_points_bytes", novel}, {"raw_depth_bytes", raw}}}};
}

}  // namespace murmur::monitor

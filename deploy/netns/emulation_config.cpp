#include "deploy/netns/emulation_config.h"

#include <cmath>

namespace murmur::netns {

void LinkConfig::validate(config::Issues& issues) const {
  issues.check(std::isfinite(loss_percent) && loss_percent >= 0.0 && loss_percent <= 100.0, "loss_percent", "must be in 0..100");
  issues.check(std::isfinite(delay_ms) && delay_ms >= 0.0 && delay_ms <= 10000.0, "delay_ms", "must be in 0..10000");
  issues.check(std::isfinite(jitter_ms) && jitter_ms >= 0.0 && jitter_ms <= delay_ms, "jitter_ms", "must be in 0..delay_ms");
  // tbf needs a burst of at least one full frame; below ~2 kB/s a 1500 B frame waits too long.
  issues.check(rate_bytes_per_s == 0 || (rate_bytes_per_s >= 2000 && rate_bytes_per_s <= 1'000'000'000), "rate_bytes_per_s",
               "must be 0 (no cap) or in 2000..1e9");
}

bool validPrefix(const std::string& prefix) {
  if (prefix.empty() || prefix.size() > 12 || prefix[0] < 'a' || prefix[0] > 'z') return false;
  for (char c : prefix)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) return false;
  return true;
}

void EmulationConfig::validate(config::Issues& issues) const {
  issues.check(prefix.empty() || validPrefix(prefix), "prefix", "must be 1..12 of a-z, 0-9, starting with a letter");
  issues.check(participants_per_namespace >= 1 && participants_per_namespace <= 120, "participants_per_namespace", "must be in 1..120");
  issues.check(rate_queue_ms >= 10.0 && rate_queue_ms <= 10000.0, "rate_queue_ms", "must be in 10..10000");
  for (std::size_t i = 0; i < links.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      issues.check(links[i].robot != links[j].robot, "links[" + std::to_string(i) + "].robot", "robot listed twice");
}

const LinkConfig& EmulationConfig::linkOf(int robot) const {
  for (const RobotLinkConfig& entry : links)
    if (entry.robot == robot) return entry.link;
  return link;
}

}  // namespace murmur::netns

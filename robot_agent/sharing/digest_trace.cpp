#include "robot_agent/sharing/digest_trace.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>

namespace murmur::sharing {

std::optional<std::string> DigestTrace::open(const std::string& path, DigestTrace& out) {
  std::error_code ec;
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  const bool fresh = !std::filesystem::exists(p, ec);
  out.out_.open(path, std::ios::app);
  if (!out.out_) return "cannot open " + path + " for appending";
  if (fresh) out.out_ << "wall_unix_s,tick,incarnation,event,components,own_components,digest\n" << std::flush;
  return std::nullopt;
}

void DigestTrace::record(double wall_unix_s, std::uint32_t tick, std::uint16_t incarnation, const std::string& event,
                         std::uint64_t components, std::uint64_t own_components, std::uint64_t digest) {
  if (!out_.is_open()) return;
  if (event == "change" && last_ && last_->first == components && last_->second == digest) return;
  last_ = std::make_pair(components, digest);
  char line[160];
  std::snprintf(line, sizeof line, "%.3f,%" PRIu32 ",%u,%s,%" PRIu64 ",%" PRIu64 ",%016" PRIx64 "\n", wall_unix_s, tick,
                static_cast<unsigned>(incarnation), event.c_str(), components, own_components, digest);
  out_ << line << std::flush;
}

}  // namespace murmur::sharing

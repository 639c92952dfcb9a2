#include "robot_agent/app/incarnation_store.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/cli/process_options.h"

namespace murmur::robot_agent {

IncarnationStore::IncarnationStore(std::string dir, int robot) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create state directory " + dir + ": " + ec.message());
  path_ = dir + "/robot_" + std::to_string(robot) + ".incarnation";
}

std::uint16_t IncarnationStore::next() {
  unsigned long last = 0;
  if (std::ifstream in(path_); in) {
    if (!(in >> last) || last > 65534) throw std::runtime_error(path_ + ": corrupt incarnation counter");
  }
  const auto next = static_cast<std::uint16_t>(last + 1);
  cli::writeFileAtomically(path_, std::to_string(next) + "\n");
  return next;
}

}  // namespace murmur::robot_agent

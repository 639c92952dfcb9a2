#include "robot_agent/app/checkpoint_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace murmur::robot_agent {

CheckpointFile::CheckpointFile(const std::string& dir, int robot)
    : path_(dir + "/robot_" + std::to_string(robot) + ".ckpt"), robot_(robot) {}

std::optional<std::string> CheckpointFile::save(const sharing::Checkpoint& checkpoint) const {
  const std::string bytes = sharing::StoreCheckpoint::encode(checkpoint);
  const std::string tmp = path_ + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot create " + tmp + ": " + std::strerror(errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      return "cannot write " + tmp + ": " + why;
    }
    done += static_cast<std::size_t>(n);
  }
  // Durable before it replaces the old one: a power cut leaves one or the other, whole.
  if (::fsync(fd) != 0 || ::close(fd) != 0) return "cannot flush " + tmp + ": " + std::strerror(errno);
  if (std::rename(tmp.c_str(), path_.c_str()) != 0) return "cannot rename " + tmp + " to " + path_ + ": " + std::strerror(errno);
  return std::nullopt;
}

CheckpointFile::Loaded CheckpointFile::load() const {
  Loaded out;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return out;  // kNone
  std::stringstream text;
  text << in.rdbuf();
  const sharing::StoreCheckpoint::Decoded decoded = sharing::StoreCheckpoint::decode(text.str());
  if (decoded.status != sharing::StoreCheckpoint::Status::kOk) {
    out.status = Loaded::Status::kUnusable;
    out.message = path_ + ": " + toString(decoded.status) + " (" + decoded.message + ")";
    return out;
  }
  if (decoded.checkpoint.robot != robot_) {
    out.status = Loaded::Status::kUnusable;
    out.message = path_ + ": written by robot " + std::to_string(decoded.checkpoint.robot) + ", not " + std::to_string(robot_);
    return out;
  }
  out.status = Loaded::Status::kOk;
  out.checkpoint = decoded.checkpoint;
  return out;
}

}  // namespace murmur::robot_agent

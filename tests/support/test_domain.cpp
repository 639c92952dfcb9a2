#include "tests/support/test_domain.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace murmur::testing {

TestDomains::TestDomains() {
  // Even ids from 100 to 228: away from the default scenario's 10/11.
  const int start = 100 + 2 * static_cast<int>(getpid() % 65);
  for (int i = 0; i < 65; ++i) {
    const int id = 100 + (start - 100 + 2 * i) % 130;
    const std::string path = "/tmp/murmur-test-domain-" + std::to_string(id) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      sim_ = id;
      fd_ = fd;
      return;
    }
    close(fd);
  }
  throw std::runtime_error("no free DDS test domain id in 100..229");
}

TestDomains::~TestDomains() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace murmur::testing

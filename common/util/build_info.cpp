#include "common/util/build_info.h"

namespace murmur::util {

const char* buildVersion() { return MURMUR_VERSION; }

std::string versionLine(const std::string& program) {
  return program + " " + buildVersion() + " (commit " + buildCommit() + ")";
}

}  // namespace murmur::util

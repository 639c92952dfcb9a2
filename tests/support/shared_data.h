#pragma once

#include <cstdlib>
#include <string>

namespace murmur::testing {

/// Folder of the public test worlds: $MURMUR_SHARED_DATA if set, else ../shared/data beside the
/// repository (where CI puts it). Tests using it fail, not skip, when it is missing and CI is set.
inline std::string sharedDataDir() {
  if (const char* dir = std::getenv("MURMUR_SHARED_DATA"); dir != nullptr && *dir != '\0') return dir;
  return std::string(MURMUR_SOURCE_DIR) + "/../shared/data";
}

}  // namespace murmur::testing

// libFuzzer driver for one entry point of tests/fuzz/fuzz_entries.h (MURMUR_FUZZ_ENTRY names it).
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const murmur::fuzz::EntryPoint entry = [] {
    const murmur::fuzz::EntryPoint e = murmur::fuzz::findEntry(MURMUR_FUZZ_ENTRY);
    if (e == nullptr) {
      std::fprintf(stderr, "no fuzz entry point named %s\n", MURMUR_FUZZ_ENTRY);
      std::abort();
    }
    return e;
  }();
  entry(data, size);
  return 0;
}

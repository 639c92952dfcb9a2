#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace murmur::fuzz {

/// One fuzzed entry point: bytes from outside the process through a decoder and the validation
/// that follows it in production. Returns normally for every input the code handles (including
/// refusals); a crash, sanitizer report or escaping exception is a finding.
using EntryPoint = void (*)(const std::uint8_t* data, std::size_t size);

/// A named entry point; `name` is also the corpus folder (tests/fuzz/corpus/<name>).
struct Entry {
  const char* name;
  EntryPoint run;
};

/// Every entry point: CDR deserialization of each IDL message (then the codec and team-map
/// validation for MapDelta/ViewDelta, pose checks for DepthFrame), the scenario YAML loader,
/// the SDF world loader, the mesh loader and the store checkpoint reader.
const std::vector<Entry>& entries();

/// The entry point called `name`, or nullptr.
EntryPoint findEntry(const std::string& name);

}  // namespace murmur::fuzz

// Every seed (tests/fuzz/corpus/<entry>/) and every input a fuzzer once crashed on
// (tests/fuzz/regressions/<entry>/) runs through the same entry point as the fuzzer, in the
// normal build: a regression crashes or throws here again. Findings in code owned elsewhere
// that are not fixed yet live in tests/fuzz/open/<entry>/ and are replayed by the disabled
// test below (run it with --gtest_also_run_disabled_tests); move a file to regressions/ with
// its fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_entries.h"

namespace murmur::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> readBytes(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return {};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

const fs::path kFuzzDir = fs::path(MURMUR_SOURCE_DIR) / "tests" / "fuzz";

class FuzzInputs : public ::testing::TestWithParam<Entry> {};

TEST_P(FuzzInputs, SeedsAndRegressionsRunCleanly) {
  const Entry entry = GetParam();
  const auto seeds = filesIn(kFuzzDir / "corpus" / entry.name);
  EXPECT_FALSE(seeds.empty()) << "no seed corpus for " << entry.name;
  std::vector<fs::path> inputs = seeds;
  for (const auto& f : filesIn(kFuzzDir / "regressions" / entry.name)) inputs.push_back(f);
  for (const auto& path : inputs) {
    SCOPED_TRACE(path.string());
    const auto bytes = readBytes(path);
    EXPECT_NO_THROW(entry.run(bytes.data(), bytes.size()));
  }
  // The empty input and a single byte are inputs like any other.
  const std::uint8_t one = 0;
  EXPECT_NO_THROW(entry.run(&one, 0));
  EXPECT_NO_THROW(entry.run(&one, 1));
}

TEST_P(FuzzInputs, DISABLED_OpenFindingsRunCleanly) {
  const Entry entry = GetParam();
  for (const auto& path : filesIn(kFuzzDir / "open" / entry.name)) {
    SCOPED_TRACE(path.string());
    const auto bytes = readBytes(path);
    EXPECT_NO_THROW(entry.run(bytes.data(), bytes.size()));
  }
}

INSTANTIATE_TEST_SUITE_P(AllEntries, FuzzInputs, ::testing::ValuesIn(entries()),
                         [](const ::testing::TestParamInfo<Entry>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace murmur::fuzz

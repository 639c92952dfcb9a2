#pragma once

#include <array>
#include <cstdint>

namespace murmur::recording::mcap {

/// Record opcodes of the MCAP format, version 0 (those McapWriter writes or readMcap reads).
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// The file's opening and closing magic.
constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

}  // namespace murmur::recording::mcap

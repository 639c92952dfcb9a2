#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace murmur::recording {

/// A file that is not a well-formed MCAP file (or one this reader does not take): the message
/// names the byte offset and what is wrong there.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding;
  std::vector<std::uint8_t> data;
};

struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

/// What a stream reader finds in an MCAP file.
struct McapContents {
  std::string profile, library;                   ///< the header's
  std::map<std::uint16_t, McapSchema> schemas;    ///< by id
  std::map<std::uint16_t, McapChannel> channels;  ///< by id
  std::vector<McapMessage> messages;              ///< in file order (murmur writes them in log-time order)
  std::uint64_t chunks = 0;                       ///< chunks opened
  bool summary_crc_checked = false;               ///< the footer gave a summary CRC and it matched
};

/// Reads a whole MCAP file (format version 0) as a stream reader does: the magic, the header,
/// every record of the data section in order (chunks opened and their CRCs checked when
/// given), the data end, the summary (its CRC checked when given), the footer and the closing
/// magic. Unknown record kinds are skipped, as the format asks. Chunks must be uncompressed
/// (what McapWriter writes). Throws McapError for a file that is truncated, corrupt, has a
/// message on a channel not yet defined, or a compressed chunk. Pure: reads only `bytes`.
McapContents readMcap(std::span<const std::uint8_t> bytes);

}  // namespace murmur::recording

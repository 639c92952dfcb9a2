#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace murmur::recording {

/// Writes an MCAP file (the container Foxglove and the ROS 2 tools read, format version 0):
/// schemas, channels and timestamped messages, messages grouped into uncompressed chunks of about
/// `chunk_bytes` with a message index per channel, then a summary (schemas, channels, statistics,
/// chunk indexes) and its offsets, so indexed readers seek and stream readers read through. The
/// chunks' and the summary's CRCs are computed (the data section's is left out, as the format
/// allows). Pure: writes to the stream it is given and owns nothing else. finish() ends
/// the file; destroying an unfinished writer finishes it.
class McapWriter {
 public:
  using Metadata = std::map<std::string, std::string>;

  /// Writes the magic and the header (profile empty, `library` naming the writer).
  McapWriter(std::ostream& out, const std::string& library, std::size_t chunk_bytes = 1 << 20);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A schema (`encoding` e.g. "omgidl", "jsonschema"); ids start at 1.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, std::span<const std::uint8_t> data);
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel (`message_encoding` e.g. "cdr", "json") of schema `schema_id` (0: none); ids
  /// start at 0.
  std::uint16_t addChannel(const std::string& topic, const std::string& message_encoding, std::uint16_t schema_id,
                           const Metadata& metadata = {});
  /// One message on `channel` at log_time_ns (nanoseconds; the recording's clock) and
  /// publish_time_ns. `channel` must have been added.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::uint8_t> data);
  void write(std::uint16_t channel, std::uint64_t log_time_ns, const std::string& data);
  /// Flushes the open chunk and writes the data end, the summary, its offsets, the footer and
  /// the closing magic. Later calls do nothing.
  void finish();

  /// Bytes written so far (the file's size once finished).
  std::uint64_t bytesWritten() const { return offset_; }
  /// bytesWritten() plus the open chunk's messages (what the file holds once that chunk is out).
  std::uint64_t bytesIncludingOpenChunk() const { return offset_ + chunk_.size(); }
  std::uint64_t messageCount() const { return message_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding;
    std::vector<std::uint8_t> data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    Metadata metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, uncompressed_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length;
  };

  void emit(const std::vector<std::uint8_t>& bytes);
  void flushChunk();

  std::ostream& out_;
  std::size_t chunk_bytes_;
  std::uint64_t offset_ = 0;
  bool finished_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk: its records, their time span and each channel's (time, offset) entries.
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_entries_;
  // Statistics.
  std::uint64_t message_count_ = 0;
  std::uint64_t first_ns_ = 0, last_ns_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::vector<std::uint32_t> sequence_;
};

/// CRC-32 (IEEE 802.3, as zlib) of `data`, continuing from `crc` (0 to start).
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace murmur::recording

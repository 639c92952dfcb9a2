#include "common/recording/mcap_writer.h"

#include <array>
#include <cassert>

#include "common/recording/mcap_format.h"

namespace murmur::recording {
namespace {

using namespace mcap;  // the format's opcodes and magic

/// Little-endian serialisation of one record's fields.
class Bytes {
 public:
  std::vector<std::uint8_t> v;
  Bytes& u8(std::uint8_t x) {
    v.push_back(x);
    return *this;
  }
  Bytes& u16(std::uint16_t x) { return le(x, 2); }
  Bytes& u32(std::uint32_t x) { return le(x, 4); }
  Bytes& u64(std::uint64_t x) { return le(x, 8); }
  Bytes& raw(std::span<const std::uint8_t> b) {
    v.insert(v.end(), b.begin(), b.end());
    return *this;
  }
  Bytes& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    v.insert(v.end(), s.begin(), s.end());
    return *this;
  }
  Bytes& bytes32(std::span<const std::uint8_t> b) {
    u32(static_cast<std::uint32_t>(b.size()));
    return raw(b);
  }
  /// A map or array: its byte length (u32), then what `fill` writes.
  template <class Fill>
  Bytes& prefixed(Fill&& fill) {
    Bytes inner;
    fill(inner);
    u32(static_cast<std::uint32_t>(inner.v.size()));
    return raw(inner.v);
  }

 private:
  Bytes& le(std::uint64_t x, int n) {
    for (int i = 0; i < n; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
    return *this;
  }
};

/// One record: opcode, content length (u64), content.
std::vector<std::uint8_t> record(Op op, const Bytes& content) {
  Bytes r;
  r.u8(op).u64(content.v.size()).raw(content.v);
  return std::move(r.v);
}

std::vector<std::uint8_t> schemaRecord(std::uint16_t id, const std::string& name, const std::string& encoding,
                                       const std::vector<std::uint8_t>& data) {
  Bytes c;
  c.u16(id).str(name).str(encoding).bytes32(data);
  return record(kSchema, c);
}

std::vector<std::uint8_t> channelRecord(std::uint16_t id, std::uint16_t schema_id, const std::string& topic,
                                        const std::string& encoding, const McapWriter::Metadata& metadata) {
  Bytes c;
  c.u16(id).u16(schema_id).str(topic).str(encoding).prefixed([&](Bytes& m) {
    for (const auto& [k, val] : metadata) m.str(k).str(val);
  });
  return record(kChannel, c);
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (const std::uint8_t b : data) crc = table[(crc ^ b) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::ostream& out, const std::string& library, std::size_t chunk_bytes)
    : out_(out), chunk_bytes_(chunk_bytes) {
  emit({kMagic.begin(), kMagic.end()});
  Bytes h;
  h.str("").str(library);
  emit(record(kHeader, h));
}

McapWriter::~McapWriter() { finish(); }

void McapWriter::emit(const std::vector<std::uint8_t>& bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  offset_ += bytes.size();
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    std::span<const std::uint8_t> data) {
  assert(!finished_);
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, {data.begin(), data.end()}});
  emit(schemaRecord(id, name, encoding, schemas_.back().data));
  return id;
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  return addSchema(name, encoding,
                   std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
}

std::uint16_t McapWriter::addChannel(const std::string& topic, const std::string& message_encoding,
                                     std::uint16_t schema_id, const Metadata& metadata) {
  assert(!finished_);
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  sequence_.push_back(0);
  // Outside any chunk, so it precedes every message of it (the open chunk is written later).
  emit(channelRecord(id, schema_id, topic, message_encoding, metadata));
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                       std::span<const std::uint8_t> data) {
  assert(!finished_ && channel < channels_.size());
  if (chunk_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  chunk_entries_[channel].emplace_back(log_time_ns, chunk_.size());
  Bytes c;
  c.u16(channel).u32(sequence_[channel]++).u64(log_time_ns).u64(publish_time_ns).raw(data);
  const std::vector<std::uint8_t> r = record(kMessage, c);
  chunk_.insert(chunk_.end(), r.begin(), r.end());
  if (message_count_ == 0) first_ns_ = last_ns_ = log_time_ns;
  first_ns_ = std::min(first_ns_, log_time_ns);
  last_ns_ = std::max(last_ns_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= chunk_bytes_) flushChunk();
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time_ns, const std::string& data) {
  write(channel, log_time_ns, log_time_ns,
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{chunk_start_ns_, chunk_end_ns_, offset_, 0, chunk_.size(), {}, 0};
  Bytes c;
  c.u64(chunk_start_ns_).u64(chunk_end_ns_).u64(chunk_.size()).u32(crc32(chunk_)).str("");
  c.u64(chunk_.size()).raw(chunk_);
  emit(record(kChunk, c));
  index.length = offset_ - index.offset;
  // The message index of every channel in the chunk, right after it.
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_entries_) {
    index.index_offsets[channel] = offset_;
    Bytes m;
    m.u16(channel).prefixed([&](Bytes& a) {
      for (const auto& [t, at] : entries) a.u64(t).u64(at);
    });
    emit(record(kMessageIndex, m));
  }
  index.index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_entries_.clear();
}

void McapWriter::finish() {
  if (finished_) return;
  flushChunk();
  finished_ = true;
  Bytes end;
  end.u32(0);  // data section CRC: not given (readers then skip its check)
  emit(record(kDataEnd, end));

  // The summary: one group per record kind, each located by a summary offset.
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> tail;  // summary, summary offsets and the footer's first fields: the summary CRC's span
  std::vector<std::array<std::uint64_t, 3>> groups;  // opcode, start, length
  const auto group = [&](Op op, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : records) {
      emit(r);
      tail.insert(tail.end(), r.begin(), r.end());
    }
    groups.push_back({op, start, offset_ - start});
  };
  std::vector<std::vector<std::uint8_t>> records;
  for (const Schema& s : schemas_) records.push_back(schemaRecord(s.id, s.name, s.encoding, s.data));
  group(kSchema, records);
  records.clear();
  for (const Channel& ch : channels_)
    records.push_back(channelRecord(ch.id, ch.schema_id, ch.topic, ch.message_encoding, ch.metadata));
  group(kChannel, records);
  Bytes stats;
  stats.u64(message_count_)
      .u16(static_cast<std::uint16_t>(schemas_.size()))
      .u32(static_cast<std::uint32_t>(channels_.size()))
      .u32(0)  // attachments
      .u32(0)  // metadata
      .u32(static_cast<std::uint32_t>(chunk_indexes_.size()))
      .u64(first_ns_)
      .u64(last_ns_)
      .prefixed([&](Bytes& m) {
        for (const auto& [channel, n] : channel_counts_) m.u16(channel).u64(n);
      });
  group(kStatistics, {record(kStatistics, stats)});
  records.clear();
  for (const ChunkIndex& ci : chunk_indexes_) {
    Bytes c;
    c.u64(ci.start_ns).u64(ci.end_ns).u64(ci.offset).u64(ci.length).prefixed([&](Bytes& m) {
      for (const auto& [channel, at] : ci.index_offsets) m.u16(channel).u64(at);
    });
    c.u64(ci.index_length).str("").u64(ci.uncompressed_size).u64(ci.uncompressed_size);
    records.push_back(record(kChunkIndex, c));
  }
  group(kChunkIndex, records);

  const std::uint64_t offsets_start = offset_;
  for (const auto& [op, start, length] : groups) {
    Bytes o;
    o.u8(static_cast<std::uint8_t>(op)).u64(start).u64(length);
    const std::vector<std::uint8_t> r = record(kSummaryOffset, o);
    emit(r);
    tail.insert(tail.end(), r.begin(), r.end());
  }
  Bytes footer_head;
  footer_head.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(offsets_start);
  tail.insert(tail.end(), footer_head.v.begin(), footer_head.v.end());
  Bytes footer = footer_head;
  footer.u32(crc32(tail));
  emit(footer.v);
  emit({kMagic.begin(), kMagic.end()});
  out_.flush();
}

}  // namespace murmur::recording

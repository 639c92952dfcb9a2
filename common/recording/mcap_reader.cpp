#include "common/recording/mcap_reader.h"

#include <array>
#include <cstring>

#include "common/recording/mcap_format.h"
#include "common/recording/mcap_writer.h"

namespace murmur::recording {
namespace {

using namespace mcap;  // the format's opcodes and magic, shared with McapWriter
constexpr std::size_t kRecordPrefix = 9;  ///< opcode and content length
constexpr std::size_t kFooterContent = 20;

/// Little-endian fields of one record's content; every read is bounds-checked against it.
class Fields {
 public:
  Fields(std::span<const std::uint8_t> content, std::uint64_t file_offset) : c_(content), at_(file_offset) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    const std::span<const std::uint8_t> b = take(u32());
    return {reinterpret_cast<const char*>(b.data()), b.size()};
  }
  std::vector<std::uint8_t> bytes32() {
    const std::span<const std::uint8_t> b = take(u32());
    return {b.begin(), b.end()};
  }
  std::map<std::string, std::string> stringMap() {
    Fields inner(take(u32()), at_ + pos_);
    std::map<std::string, std::string> out;
    while (!inner.done()) {
      std::string key = inner.str();
      out[key] = inner.str();
    }
    return out;
  }
  std::span<const std::uint8_t> take(std::uint64_t n) {
    if (n > c_.size() - pos_) fail("a field of " + std::to_string(n) + " bytes runs past its record");
    const std::span<const std::uint8_t> b = c_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return b;
  }
  std::span<const std::uint8_t> rest() { return take(c_.size() - pos_); }
  bool done() const { return pos_ == c_.size(); }
  std::uint64_t offset() const { return at_ + pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw McapError("MCAP: at byte " + std::to_string(at_ + pos_) + ": " + what);
  }

 private:
  std::uint64_t le(int n) {
    const std::span<const std::uint8_t> b = take(static_cast<std::uint64_t>(n));
    std::uint64_t x = 0;
    for (int i = 0; i < n; ++i) x |= static_cast<std::uint64_t>(b[static_cast<std::size_t>(i)]) << (8 * i);
    return x;
  }

  std::span<const std::uint8_t> c_;
  std::uint64_t at_;
  std::size_t pos_ = 0;
};

struct Record {
  std::uint8_t op = 0;
  std::span<const std::uint8_t> content;
  std::uint64_t offset = 0;  ///< of the opcode, in the file
};

/// The records of `bytes` (a file region starting at file offset `base`), in order.
class Records {
 public:
  Records(std::span<const std::uint8_t> bytes, std::uint64_t base) : b_(bytes), base_(base) {}
  bool done() const { return pos_ == b_.size(); }
  Record next() {
    if (b_.size() - pos_ < kRecordPrefix) throw McapError("MCAP: at byte " + std::to_string(base_ + pos_) + ": truncated record");
    Record r;
    r.offset = base_ + pos_;
    r.op = b_[pos_];
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(b_[pos_ + 1 + static_cast<std::size_t>(i)]) << (8 * i);
    if (length > b_.size() - pos_ - kRecordPrefix)
      throw McapError("MCAP: at byte " + std::to_string(r.offset) + ": record 0x" + hex(r.op) + " of " + std::to_string(length) +
                      " bytes runs past the end (truncated file?)");
    r.content = b_.subspan(pos_ + kRecordPrefix, static_cast<std::size_t>(length));
    pos_ += kRecordPrefix + static_cast<std::size_t>(length);
    return r;
  }
  std::size_t position() const { return pos_; }

  static std::string hex(std::uint8_t op) {
    static const char* digits = "0123456789abcdef";
    return {digits[op >> 4], digits[op & 0xF]};
  }

 private:
  std::span<const std::uint8_t> b_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

class Reader {
 public:
  explicit Reader(McapContents& out) : out_(out) {}

  /// Handles one data-section record (in the file or inside a chunk). Returns false at the data end.
  bool dataRecord(const Record& r, bool in_chunk) {
    Fields f(r.content, r.offset + kRecordPrefix);
    switch (r.op) {
      case kSchema: {
        McapSchema s;
        s.id = f.u16();
        s.name = f.str();
        s.encoding = f.str();
        s.data = f.bytes32();
        if (s.id == 0) f.fail("schema id 0 is reserved");
        out_.schemas[s.id] = std::move(s);
        return true;
      }
      case kChannel: {
        McapChannel ch;
        ch.id = f.u16();
        ch.schema_id = f.u16();
        ch.topic = f.str();
        ch.message_encoding = f.str();
        ch.metadata = f.stringMap();
        if (ch.schema_id != 0 && !out_.schemas.count(ch.schema_id))
          f.fail("channel " + std::to_string(ch.id) + " names schema " + std::to_string(ch.schema_id) + ", not defined before it");
        out_.channels[ch.id] = std::move(ch);
        return true;
      }
      case kMessage: {
        McapMessage m;
        m.channel = f.u16();
        m.sequence = f.u32();
        m.log_time_ns = f.u64();
        m.publish_time_ns = f.u64();
        const std::span<const std::uint8_t> data = f.rest();
        m.data.assign(data.begin(), data.end());
        if (!out_.channels.count(m.channel)) f.fail("message on channel " + std::to_string(m.channel) + ", not defined before it");
        out_.messages.push_back(std::move(m));
        return true;
      }
      case kChunk:
        if (in_chunk) f.fail("a chunk inside a chunk");
        chunk(f);
        return true;
      case kDataEnd:
        if (in_chunk) f.fail("a data end inside a chunk");
        return false;
      case kHeader:
      case kFooter:
        f.fail("record 0x" + Records::hex(r.op) + " in the data section");
      default:
        return true;  // message indexes, attachments, metadata, and kinds this reader does not know
    }
  }

 private:
  void chunk(Fields& f) {
    f.u64();  // start time
    f.u64();  // end time
    const std::uint64_t uncompressed_size = f.u64();
    const std::uint32_t crc = f.u32();
    const std::string compression = f.str();
    const std::uint64_t records_offset = f.offset() + 8;
    const std::span<const std::uint8_t> records = f.take(f.u64());
    if (!compression.empty()) f.fail("compressed chunk ('" + compression + "'): murmur's reader takes uncompressed chunks only");
    if (records.size() != uncompressed_size)
      f.fail("chunk of " + std::to_string(records.size()) + " bytes says " + std::to_string(uncompressed_size));
    if (crc != 0 && crc32(records) != crc) f.fail("chunk CRC mismatch (corrupt chunk)");
    Records inner(records, records_offset);
    while (!inner.done()) dataRecord(inner.next(), true);
    ++out_.chunks;
  }

  McapContents& out_;
};

}  // namespace

McapContents readMcap(std::span<const std::uint8_t> bytes) {
  McapContents out;
  const std::size_t min_size = 2 * kMagic.size() + kRecordPrefix + kFooterContent;
  if (bytes.size() < kMagic.size() || std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0)
    throw McapError("MCAP: at byte 0: not an MCAP file (no magic)");
  if (bytes.size() < min_size || std::memcmp(bytes.data() + bytes.size() - kMagic.size(), kMagic.data(), kMagic.size()) != 0)
    throw McapError("MCAP: at byte " + std::to_string(bytes.size()) + ": no closing magic (truncated or unfinished file)");
  Records records(bytes.subspan(kMagic.size(), bytes.size() - 2 * kMagic.size()), kMagic.size());
  Record header = records.next();
  if (header.op != kHeader) throw McapError("MCAP: at byte 8: the first record is 0x" + Records::hex(header.op) + ", not a header");
  Fields h(header.content, header.offset + kRecordPrefix);
  out.profile = h.str();
  out.library = h.str();
  Reader reader(out);
  bool data_end = false;
  while (!records.done()) {
    const Record r = records.next();
    if (!reader.dataRecord(r, false)) {
      data_end = true;
      break;
    }
  }
  if (!data_end) throw McapError("MCAP: no data end record (truncated file?)");
  // The summary (copies of schemas and channels, statistics, indexes) up to the footer.
  std::uint64_t footer_offset = 0;
  Fields footer({}, 0);
  while (!records.done()) {
    const Record r = records.next();
    if (r.op == kFooter) {
      footer_offset = r.offset;
      footer = Fields(r.content, r.offset + kRecordPrefix);
      if (!records.done()) throw McapError("MCAP: at byte " + std::to_string(r.offset) + ": records after the footer");
      break;
    }
  }
  if (footer_offset == 0) throw McapError("MCAP: no footer");
  const std::uint64_t summary_start = footer.u64();
  footer.u64();  // summary offset start
  const std::uint32_t summary_crc = footer.u32();
  if (summary_start != 0 && summary_crc != 0) {
    if (summary_start >= footer_offset) footer.fail("summary start " + std::to_string(summary_start) + " past the footer");
    // From the summary's first byte through the footer's summary offset start field.
    const std::uint64_t end = footer_offset + kRecordPrefix + 16;
    if (crc32(bytes.subspan(static_cast<std::size_t>(summary_start), static_cast<std::size_t>(end - summary_start))) != summary_crc)
      throw McapError("MCAP: at byte " + std::to_string(summary_start) + ": summary CRC mismatch (corrupt summary)");
    out.summary_crc_checked = true;
  }
  return out;
}

}  // namespace murmur::recording

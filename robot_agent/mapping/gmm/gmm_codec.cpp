#include "robot_agent/mapping/gmm/gmm_codec.h"

#include <array>
#include <bit>
#include <cstring>
#include <string>

#include <Eigen/Eigenvalues>

#include "robot_agent/mapping/gmm/gmm_store.h"

namespace murmur::mapping::gmm_codec {
namespace {

constexpr std::array<std::uint8_t, 4> kMagic{'M', 'G', 'M', 'M'};

constexpr std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = makeCrcTable();

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { uint(v, 2); }
  void u32(std::uint32_t v) { uint(v, 4); }
  void u64(std::uint64_t v) { uint(v, 8); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void bytes(const char* s) { out_.insert(out_.end(), s, s + std::strlen(s)); }

 private:
  void uint(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

// Little-endian reads at a position already bounds-checked by the caller.
std::uint64_t readUint(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}
float readF32(const std::uint8_t* p) { return std::bit_cast<float>(static_cast<std::uint32_t>(readUint(p, 4))); }

DecodeResult fail(DecodeStatus status, std::string message) {
  DecodeResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (const std::uint8_t b : bytes) c = kCrcTable[(c ^ b) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

std::vector<std::uint8_t> encode(std::span<const GaussianComponent> components) {
  std::vector<std::uint8_t> out;
  out.reserve(encodedBytes(components.size()));
  Writer w(out);
  for (const std::uint8_t m : kMagic) w.u8(m);
  w.u16(kVersion);
  w.u16(static_cast<std::uint16_t>(kRecordBytes));
  w.u64(components.size());
  w.u32(0);  // CRC, patched below
  w.u32(0);
  for (const GaussianComponent& c : components) {
    w.u64(c.id.value);
    w.f32(c.support);
    for (int i = 0; i < 3; ++i) w.f32(c.origin_W[i]);
    for (int i = 0; i < 3; ++i) w.f32(c.mean_W[i]);
    for (int r = 0; r < 3; ++r)
      for (int k = r; k < 3; ++k) w.f32(c.covariance(r, k));
    w.u8(c.in_range ? 1 : 0);
  }
  const std::uint32_t crc = crc32(std::span<const std::uint8_t>(out).subspan(kHeaderBytes));
  for (int i = 0; i < 4; ++i) out[16 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
  return out;
}

DecodeResult decode(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kHeaderBytes) {
    return fail(DecodeStatus::kTruncated, "truncated header: " + std::to_string(bytes.size()) + " of " +
                                              std::to_string(kHeaderBytes) + " bytes");
  }
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kMagic.data(), kMagic.size()) != 0) return fail(DecodeStatus::kBadMagic, "not a murmur GMM file (bad magic)");
  const auto version = static_cast<std::uint16_t>(readUint(p + 4, 2));
  if (version != kVersion) {
    return fail(DecodeStatus::kUnsupportedVersion, "unsupported format version " + std::to_string(version) +
                                                       " (this build reads " + std::to_string(kVersion) + ")");
  }
  const auto record = static_cast<std::uint16_t>(readUint(p + 6, 2));
  if (record != kRecordBytes) {
    return fail(DecodeStatus::kBadRecordSize, "record size " + std::to_string(record) + " instead of " +
                                                  std::to_string(kRecordBytes));
  }
  const std::uint64_t count = readUint(p + 8, 8);
  const std::size_t payload = bytes.size() - kHeaderBytes;
  if (count > payload / kRecordBytes) {  // division first: a huge count cannot overflow
    return fail(DecodeStatus::kTruncated, "truncated: header announces " + std::to_string(count) +
                                              " components, payload holds " +
                                              std::to_string(payload / kRecordBytes));
  }
  if (count * kRecordBytes != payload) {
    return fail(DecodeStatus::kTrailingBytes, std::to_string(payload - count * kRecordBytes) +
                                                  " bytes after the last component");
  }
  if (readUint(p + 20, 4) != 0) return fail(DecodeStatus::kBadMagic, "reserved header field is not 0");
  const auto expected_crc = static_cast<std::uint32_t>(readUint(p + 16, 4));
  if (crc32(bytes.subspan(kHeaderBytes)) != expected_crc) {
    return fail(DecodeStatus::kChecksumMismatch, "checksum mismatch: the component records are corrupted");
  }
  DecodeResult result;
  result.components.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t n = 0; n < count; ++n) {
    const std::uint8_t* r = p + kHeaderBytes + n * kRecordBytes;
    GaussianComponent c;
    c.id.value = readUint(r, 8);
    c.support = readF32(r + 8);
    for (int i = 0; i < 3; ++i) c.origin_W[i] = readF32(r + 12 + 4 * i);
    for (int i = 0; i < 3; ++i) c.mean_W[i] = readF32(r + 24 + 4 * i);
    int k = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b, ++k) {
        c.covariance(a, b) = readF32(r + 36 + 4 * k);
        c.covariance(b, a) = c.covariance(a, b);
      }
    const std::uint8_t flag = r[60];
    c.in_range = flag == 1;
    if (flag > 1 || !GmmStore::isValid(c)) {
      return fail(DecodeStatus::kInvalidComponent, "component " + std::to_string(n) + " (id " +
                                                       std::to_string(c.id.value) + ") is invalid");
    }
    result.components.push_back(c);
  }
  return result;
}

std::vector<std::uint8_t> encodePly(std::span<const GaussianComponent> components) {
  std::vector<std::uint8_t> out;
  Writer w(out);
  const std::string header = "ply\nformat binary_little_endian 1.0\ncomment murmur GMM: mean, support, sensor origin, "
                             "1-sigma semi-axes a0 >= a1 >= a2\nelement vertex " +
                             std::to_string(components.size()) +
                             "\nproperty float x\nproperty float y\nproperty float z\nproperty float support\n"
                             "property uchar in_range\nproperty float ox\nproperty float oy\nproperty float oz\n"
                             "property float a0x\nproperty float a0y\nproperty float a0z\n"
                             "property float a1x\nproperty float a1y\nproperty float a1z\n"
                             "property float a2x\nproperty float a2y\nproperty float a2z\nend_header\n";
  w.bytes(header.c_str());
  for (const GaussianComponent& c : components) {
    for (int i = 0; i < 3; ++i) w.f32(c.mean_W[i]);
    w.f32(c.support);
    w.u8(c.in_range ? 1 : 0);
    for (int i = 0; i < 3; ++i) w.f32(c.origin_W[i]);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(c.covariance);
    for (int axis = 2; axis >= 0; --axis) {  // eigenvalues ascending: write largest first
      const Eigen::Vector3f a = eig.eigenvectors().col(axis) * std::sqrt(std::max(eig.eigenvalues()[axis], 0.0F));
      for (int i = 0; i < 3; ++i) w.f32(a[i]);
    }
  }
  return out;
}

}  // namespace murmur::mapping::gmm_codec

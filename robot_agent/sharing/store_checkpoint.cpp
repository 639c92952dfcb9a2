#include "robot_agent/sharing/store_checkpoint.h"

#include <cmath>
#include <cstring>

namespace murmur::sharing {
namespace {

constexpr char kMagic[8] = {'M', 'U', 'R', 'M', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 2 + 2 + 8 + 4 + 4;
constexpr std::size_t kChecksumBytes = 8;

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : bytes) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return h;
}

class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) {}
  void u(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xffU));
  }
  void f(float value) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    u(bits, 4);
  }

 private:
  std::string& out_;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  std::uint64_t u(int bytes) {
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= std::uint64_t{static_cast<unsigned char>(in_[pos_ + i])} << (8 * i);
    pos_ += static_cast<std::size_t>(bytes);
    return v;
  }
  float f() {
    const auto bits = static_cast<std::uint32_t>(u(4));
    float value = 0.0F;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

 private:
  std::string_view in_;
  std::size_t pos_ = 0;
};

StoreCheckpoint::Decoded failure(StoreCheckpoint::Status status, std::string message) {
  StoreCheckpoint::Decoded d;
  d.status = status;
  d.message = std::move(message);
  return d;
}

}  // namespace

const char* toString(StoreCheckpoint::Status status) {
  switch (status) {
    case StoreCheckpoint::Status::kOk: return "ok";
    case StoreCheckpoint::Status::kTruncated: return "truncated";
    case StoreCheckpoint::Status::kBadMagic: return "not a murmur checkpoint";
    case StoreCheckpoint::Status::kBadVersion: return "unsupported version";
    case StoreCheckpoint::Status::kBadChecksum: return "checksum mismatch";
    case StoreCheckpoint::Status::kBadRecord: return "invalid record";
  }
  return "unknown";
}

std::string StoreCheckpoint::encode(const Checkpoint& cp) {
  std::string out;
  out.reserve(kHeaderBytes + cp.components.size() * kComponentBytes + cp.contributions.size() * kContributionBytes +
              kChecksumBytes);
  out.append(kMagic, sizeof kMagic);
  Writer w(out);
  w.u(kVersion, 4);
  w.u(cp.robot, 2);
  w.u(cp.incarnation, 2);
  w.u(cp.stamp_ns, 8);
  w.u(cp.components.size(), 4);
  w.u(cp.contributions.size(), 4);
  for (const mapping::GaussianComponent& c : cp.components) {
    w.u(c.id.value, 8);
    w.f(c.support);
    for (int i = 0; i < 3; ++i) w.f(c.origin_W[i]);
    for (int i = 0; i < 3; ++i) w.f(c.mean_W[i]);
    for (int r = 0; r < 3; ++r)
      for (int col = r; col < 3; ++col) w.f(c.covariance(r, col));
    w.u(c.in_range ? 1 : 0, 1);
  }
  for (const Contribution& k : cp.contributions) {
    w.u(k.id.value, 8);
    w.u(k.robot, 2);
    w.f(k.value);
  }
  w.u(fnv1a(out), 8);
  return out;
}

StoreCheckpoint::Decoded StoreCheckpoint::decode(std::string_view bytes) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return bytes.size() < sizeof kMagic ? failure(Status::kTruncated, "shorter than the header")
                                        : failure(Status::kBadMagic, "wrong magic bytes");
  if (bytes.size() < kHeaderBytes + kChecksumBytes) return failure(Status::kTruncated, "shorter than the header");
  Reader r(bytes.substr(sizeof kMagic));
  const auto version = static_cast<std::uint32_t>(r.u(4));
  if (version != kVersion)
    return failure(Status::kBadVersion, "version " + std::to_string(version) + ", this build reads " + std::to_string(kVersion));
  Decoded d;
  Checkpoint& cp = d.checkpoint;
  cp.robot = static_cast<std::uint16_t>(r.u(2));
  cp.incarnation = static_cast<std::uint16_t>(r.u(2));
  cp.stamp_ns = r.u(8);
  const std::uint64_t n_components = r.u(4);
  const std::uint64_t n_contributions = r.u(4);
  const std::uint64_t expected = kHeaderBytes + n_components * kComponentBytes + n_contributions * kContributionBytes + kChecksumBytes;
  if (bytes.size() < expected)
    return failure(Status::kTruncated, std::to_string(bytes.size()) + " bytes, the header announces " + std::to_string(expected));
  if (bytes.size() > expected) return failure(Status::kBadChecksum, "trailing bytes after the checksum");
  Reader tail(bytes.substr(expected - kChecksumBytes));
  if (tail.u(8) != fnv1a(bytes.substr(0, expected - kChecksumBytes))) return failure(Status::kBadChecksum, "content altered");
  cp.components.resize(n_components);
  for (mapping::GaussianComponent& c : cp.components) {
    c.id.value = r.u(8);
    c.support = r.f();
    for (int i = 0; i < 3; ++i) c.origin_W[i] = r.f();
    for (int i = 0; i < 3; ++i) c.mean_W[i] = r.f();
    for (int row = 0; row < 3; ++row)
      for (int col = row; col < 3; ++col) c.covariance(row, col) = c.covariance(col, row) = r.f();
    c.in_range = r.u(1) != 0;
    if (!c.mean_W.allFinite() || !c.origin_W.allFinite() || !c.covariance.allFinite() || !std::isfinite(c.support))
      return failure(Status::kBadRecord, "component " + std::to_string(c.id.value) + " is not finite");
  }
  cp.contributions.resize(n_contributions);
  for (Contribution& k : cp.contributions) {
    k.id.value = r.u(8);
    k.robot = static_cast<std::uint16_t>(r.u(2));
    k.value = r.f();
    if (!std::isfinite(k.value) || k.value < 0.0F)
      return failure(Status::kBadRecord, "contribution to " + std::to_string(k.id.value) + " is not a support");
  }
  return d;
}

}  // namespace murmur::sharing

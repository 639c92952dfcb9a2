#pragma once

#include <array>
#include <cstdint>

namespace murmur::monitor {

/// Cells per block edge of the reachable set's sparse blocks.
constexpr int kBlockSide = 8;

/// One block of 8 x 8 x 8 cells as 512 bits: word z is the slice at local z, bit x + 8 y in it.
using BlockBits = std::array<std::uint64_t, 8>;

/// The six face directions, +x, -x, +y, -y, +z, -z.
enum class Face { kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };

namespace block_bits {

constexpr std::uint64_t kX0 = 0x0101010101010101ULL;  // bits with local x = 0
constexpr std::uint64_t kX7 = 0x8080808080808080ULL;  // bits with local x = 7
constexpr std::uint64_t kY0 = 0x00000000000000FFULL;  // bits with local y = 0
constexpr std::uint64_t kY7 = 0xFF00000000000000ULL;  // bits with local y = 7

/// Bit of local cell (x, y, z) within word z.
constexpr std::uint64_t bit(int x, int y) { return std::uint64_t{1} << (x + 8 * y); }

/// The cells x0..x1, y0..y1, z0..z1 (inclusive, local); empty when a range is empty.
constexpr BlockBits boxMask(int x0, int x1, int y0, int y1, int z0, int z1) {
  BlockBits out{};
  if (x0 > x1 || y0 > y1 || z0 > z1) return out;
  const std::uint64_t row = ((std::uint64_t{1} << (x1 + 1)) - 1) & ~((std::uint64_t{1} << x0) - 1);
  std::uint64_t slice = 0;
  for (int y = y0; y <= y1; ++y) slice |= row << (8 * y);
  for (int z = z0; z <= z1; ++z) out[static_cast<std::size_t>(z)] = slice;
  return out;
}

/// The x-y neighbours of the cells of one slice (no wrap across rows).
constexpr std::uint64_t growInSlice(std::uint64_t w) {
  return w | ((w << 1) & ~kX0) | ((w >> 1) & ~kX7) | (w << 8) | (w >> 8);
}

/// Grows `reached` (a subset of `free`) to every cell of `free` it joins by a 6-connected path
/// inside the block: a flood fill by bit dilation, a slice at a time.
inline void floodWithin(BlockBits& reached, const BlockBits& free) {
  bool changed = true;
  while (changed) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {  // up the slices, then down: z spreads in one sweep each way
      for (int s = 0; s < 8; ++s) {
        const int z = pass == 0 ? s : 7 - s;
        const auto zi = static_cast<std::size_t>(z);
        std::uint64_t w = reached[zi];
        if (z > 0) w |= reached[zi - 1] & free[zi];
        if (z < 7) w |= reached[zi + 1] & free[zi];
        for (std::uint64_t next = growInSlice(w) & free[zi]; next != w; next = growInSlice(w) & free[zi]) w = next;
        if (w != reached[zi]) {
          reached[zi] = w;
          changed = true;
        }
      }
    }
  }
}

/// The cells of `bits` on the given face, moved onto the opposite face of the neighbour block
/// across it (the cells they touch there).
constexpr BlockBits acrossFace(const BlockBits& bits, Face face) {
  BlockBits out{};
  switch (face) {
    case Face::kPlusX: for (std::size_t z = 0; z < 8; ++z) out[z] = (bits[z] & kX7) >> 7; break;
    case Face::kMinusX: for (std::size_t z = 0; z < 8; ++z) out[z] = (bits[z] & kX0) << 7; break;
    case Face::kPlusY: for (std::size_t z = 0; z < 8; ++z) out[z] = (bits[z] & kY7) >> 56; break;
    case Face::kMinusY: for (std::size_t z = 0; z < 8; ++z) out[z] = (bits[z] & kY0) << 56; break;
    case Face::kPlusZ: out[0] = bits[7]; break;
    case Face::kMinusZ: out[7] = bits[0]; break;
  }
  return out;
}

/// True when no bit is set.
constexpr bool empty(const BlockBits& bits) {
  std::uint64_t any = 0;
  for (const std::uint64_t w : bits) any |= w;
  return any == 0;
}

/// Number of set bits.
inline int count(const BlockBits& bits) {
  int n = 0;
  for (const std::uint64_t w : bits) n += __builtin_popcountll(w);
  return n;
}

}  // namespace block_bits
}  // namespace murmur::monitor

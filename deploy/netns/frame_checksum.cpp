#include "deploy/netns/frame_checksum.h"

namespace murmur::netns {

std::uint16_t onesComplementSum(const std::uint8_t* data, std::size_t length, std::uint32_t initial) {
  std::uint64_t sum = initial;
  for (std::size_t i = 0; i + 1 < length; i += 2) sum += static_cast<std::uint32_t>(data[i] << 8 | data[i + 1]);
  if (length % 2 == 1) sum += static_cast<std::uint32_t>(data[length - 1] << 8);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<std::uint16_t>(sum);
}

bool completeL4Checksum(std::uint8_t* frame, std::size_t length) {
  constexpr std::size_t kEth = 14;
  if (length < kEth + 20 || frame[12] != 0x08 || frame[13] != 0x00) return false;
  std::uint8_t* ip = frame + kEth;
  const std::size_t ihl = static_cast<std::size_t>(ip[0] & 0x0F) * 4;
  const std::size_t total = static_cast<std::size_t>(ip[2] << 8 | ip[3]);
  const bool fragment = (ip[6] & 0x3F) != 0 || ip[7] != 0;  // MF set or an offset
  if ((ip[0] >> 4) != 4 || ihl < 20 || total < ihl || kEth + total > length || fragment) return false;
  const std::uint8_t protocol = ip[9];
  std::size_t offset;
  if (protocol == 17) offset = 6;
  else if (protocol == 6) offset = 16;
  else return false;
  std::uint8_t* l4 = ip + ihl;
  const std::size_t l4_length = total - ihl;
  if (l4_length < offset + 2) return false;
  l4[offset] = 0;
  l4[offset + 1] = 0;
  // Pseudo header: addresses, protocol, L4 length.
  std::uint32_t pseudo = onesComplementSum(ip + 12, 8, 0);
  pseudo += protocol + static_cast<std::uint32_t>(l4_length);
  std::uint16_t sum = static_cast<std::uint16_t>(~onesComplementSum(l4, l4_length, pseudo));
  if (protocol == 17 && sum == 0) sum = 0xFFFF;  // 0 means "no checksum" in UDP
  l4[offset] = static_cast<std::uint8_t>(sum >> 8);
  l4[offset + 1] = static_cast<std::uint8_t>(sum & 0xFF);
  return true;
}

}  // namespace murmur::netns

#pragma once

#include <cstddef>
#include <cstdint>

namespace murmur::netns {

/// Completes the TCP/UDP checksum of an unfragmented IPv4 Ethernet frame in place. Frames
/// taken off a veth by a packet socket may carry only the partial checksum of the sender's
/// offload (TP_STATUS_CSUMNOTREADY); re-injected into a tap they would be dropped. Returns
/// false (frame unchanged) for anything else.
bool completeL4Checksum(std::uint8_t* frame, std::size_t length);

/// The RFC 1071 one's-complement sum of `length` bytes folded into 16 bits (not inverted).
std::uint16_t onesComplementSum(const std::uint8_t* data, std::size_t length, std::uint32_t initial);

}  // namespace murmur::netns

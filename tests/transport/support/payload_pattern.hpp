#pragma once
// Deterministic payloads for the transport tests: the bytes of packet `sequence` from `sender`
// with `size` bytes, so that the receiving process can check every byte without a side channel.
#include <cstdint>
#include <vector>

namespace tacit::test {

/// Byte i of the payload of (sender, sequence). Every byte depends on all three values.
inline std::uint8_t pattern_byte(std::uint16_t sender, std::uint32_t sequence, std::size_t i) {
  return static_cast<std::uint8_t>((sequence * 131u + i * 7u + sender * 17u + (i >> 3)) & 0xFFu);
}

/// Payload length of packet `sequence` for a run with maximum `size`: cycles through
/// 0..size so that the empty payload and the full 128 bytes are both on the wire.
inline std::size_t pattern_size(std::uint32_t sequence, std::size_t size) {
  return size == 0 ? 0 : (sequence % 5 == 4 ? size : (sequence * 37u) % (size + 1));
}

inline std::vector<std::uint8_t> pattern_payload(std::uint16_t sender, std::uint32_t sequence,
                                                 std::size_t size) {
  std::vector<std::uint8_t> p(pattern_size(sequence, size));
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = pattern_byte(sender, sequence, i);
  return p;
}

}  // namespace tacit::test

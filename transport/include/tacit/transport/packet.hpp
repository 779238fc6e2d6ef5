#pragma once
// The team packet as the application sees it. Mirrors idl/tacit_team.idl (TeamPacket); no vendor
// type ever crosses the transport interface.
#include <cstdint>
#include <vector>

#include "tacit/transport/clock.hpp"

namespace tacit {

/// Maximum payload of one team packet (RoboCup SPL: 128 bytes). The IDL bound is the same.
inline constexpr std::size_t kMaxTeamPayload = 128;

/// Flags carried in TeamPacket::flags.
enum PacketFlag : std::uint8_t {
  kPacketTruncated = 1 << 0,  ///< the shaper cut the payload to the size limit on the way
};

struct TeamPacket {
  std::uint16_t team = 0;
  std::uint16_t sender = 0;
  std::uint32_t sequence = 0;   ///< per-sender, incremented by the sending channel
  TimeNs send_stamp_ns = 0;     ///< sender's clock at publish
  std::uint8_t flags = 0;
  std::vector<std::uint8_t> payload;  ///< application bytes, at most kMaxTeamPayload
};

struct ReceivedPacket {
  TeamPacket packet;
  TimeNs receive_stamp_ns = 0;  ///< receiver's clock when the sample was taken from the backend
};

}  // namespace tacit

#pragma once
// The team packet as the application sees it. Mirrors idl/tacit_team.idl (TeamPacket); no vendor
// type ever crosses the transport interface.
#include <cstdint>
#include <span>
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

/// The packet a channel publishes for `payload`: stamped with its team, sender, sequence number
/// and send time. Every backend's publish() builds its packet with this.
inline TeamPacket make_team_packet(std::uint16_t team, std::uint16_t sender, std::uint32_t sequence,
                                   TimeNs send_stamp_ns, std::span<const std::uint8_t> payload) {
  TeamPacket packet;
  packet.team = team;
  packet.sender = sender;
  packet.sequence = sequence;
  packet.send_stamp_ns = send_stamp_ns;
  packet.payload.assign(payload.begin(), payload.end());
  return packet;
}

struct ReceivedPacket {
  TeamPacket packet;
  TimeNs receive_stamp_ns = 0;  ///< receiver's clock when the sample was taken from the backend
};

}  // namespace tacit

#pragma once
// The spl-udp team transport (backend name "spl-udp"): the RoboCup SPL's team messages. Every
// publish() is one UDP datagram of the payload alone (at most 128 bytes, exactly the bytes the
// codec and the authentication wrote: no header, no framing) sent to broadcast_address on port
// 10000 + team (TransportConfig::team_port overrides it). No discovery traffic.
//
// Receiving: one socket bound to 0.0.0.0:<team port> with SO_REUSEADDR + SO_REUSEPORT (robots
// and a GameController on one host share the port; a broadcast reaches every socket). A
// datagram from this channel's own send socket (its source address and port: the send socket
// is bound to interface_address and a port of its own) is dropped and counted in
// own_samples_ignored. Longer than 128 bytes: oversize_dropped. Otherwise it is delivered with
//   team     = the channel's team (the port is the team's: another team uses another port),
//   sender   = the payload's byte 1 (the codec's sender byte), 0 for a shorter datagram,
//   sequence = per sender, the arrivals numbered 1, 2, ... (nothing is on the wire; so the
//              packet path's duplicate filter passes every datagram and its receive-loss
//              estimate stays 0; a duplicate is caught by the agent's stamp checks, and a
//              replay by the authentication's counter window when the team has a key),
//   send_stamp_ns = receive_stamp_ns.
// matched_peers() is -1 (unknown: no discovery), so the packet path does not hold sends.
// open_local() opens the local topics on a DDS participant of local_backend (cyclonedds by
// default) with the same domain and interface: perception, role and status stay on DDS.
#include <cstdint>

#include "tacit/transport/transport.hpp"

namespace tacit {

inline constexpr std::uint16_t kSplTeamPortBase = 10000;

/// The team messages' UDP port: config.team_port, or 10000 + team when that is 0.
std::uint16_t spl_team_port(const TransportConfig& config, std::uint16_t team);

}  // namespace tacit

#pragma once
// Whether a DDS domain's RTPS ports can be taken by other programs' sockets on this host.
//
// DDSI-RTPS maps domain d to well-known UDP ports from 7400 + 250·d (PB = 7400, DG = 250; the
// defaults of both vendors). Linux hands out ephemeral ports from net.ipv4.ip_local_port_range,
// by default 32768..60999, so domains above 100 lie inside it. A socket of any other process (a
// Cyclone participant of another domain binds its unicast sockets there) can then hold one of
// this domain's ports and receive its discovery traffic; DDSI does not carry the domain id, so
// participants of two domains can match. tacitd warns at start when that can happen.
#include <cstdint>
#include <optional>
#include <string_view>

namespace tacit {

/// A closed range of UDP ports [first, last].
struct PortRange {
  std::uint32_t first = 0;
  std::uint32_t last = 0;
};

/// The 250 RTPS ports of `domain`: [7400 + 250·domain, 7400 + 250·domain + 249].
PortRange rtps_domain_ports(std::uint32_t domain);

/// Parses the text of /proc/sys/net/ipv4/ip_local_port_range ("32768\t60999\n"). Returns
/// nullopt unless it is two decimal numbers separated by blanks, first ≤ last ≤ 65535.
std::optional<PortRange> parse_port_range(std::string_view text);

/// Whether the two ranges share a port.
bool overlaps(PortRange a, PortRange b);

/// Reads this host's ephemeral port range; nullopt if the file is missing or malformed.
std::optional<PortRange> read_ephemeral_port_range();

}  // namespace tacit

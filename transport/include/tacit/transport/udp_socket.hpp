#pragma once
// A bound IPv4 UDP socket for the SPL's UDP ports: the one place that opens one, for the spl-udp
// transport (team messages), tacitd's GameController input and the live simulator's
// GameController stand-in.
#include <cstdint>
#include <string>

namespace tacit {

/// Socket options set before the bind.
struct UdpSocketOptions {
  /// SO_REUSEADDR: share the port with the teammates and a GameController on the same host.
  bool reuse_address = false;
  /// SO_REUSEPORT (alone it would load-balance unicast among the sockets sharing the port).
  bool reuse_port = false;
  bool broadcast = false;  ///< SO_BROADCAST: may send to a broadcast address
  int receive_buffer = 0;  ///< SO_RCVBUF in bytes; 0 leaves the system's default
};

/// A non-blocking, close-on-exec UDP socket bound to `address` (IPv4, network byte order, e.g.
/// htonl(INADDR_ANY)) and `port` (host byte order; 0: one the system picks). Returns the
/// descriptor, which the caller closes. Throws TransportError "<what>: socket: <reason>" or
/// "<what>: bind: <reason>" (the reason from errno), with nothing left open.
int bound_udp_socket(std::uint32_t address, std::uint16_t port, const UdpSocketOptions& options,
                     const std::string& what);

/// The local port `fd` is bound to (host byte order), 0 if it cannot be read.
std::uint16_t bound_udp_port(int fd);

}  // namespace tacit

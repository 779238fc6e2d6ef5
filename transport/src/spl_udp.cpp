// The spl-udp backend: team messages as the RoboCup SPL rule book has them — UDP broadcasts of
// at most 128 bytes to port 10000 + team, the payload exactly as the codec (and the
// authentication's trailer) wrote it, no framing, no discovery. See spl_udp.hpp.
#include "tacit/transport/spl_udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <map>
#include <string>

#include "backends.hpp"
#include "tacit/transport/udp_socket.hpp"

namespace tacit {
namespace {

std::uint32_t ipv4(const std::string& text, const char* key) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1)
    throw TransportError(std::string("spl-udp transport: ") + key + " '" + text +
                         "' is not an IPv4 address (dotted quad)");
  return a.s_addr;
}

class SplUdpChannel final : public Channel {
 public:
  SplUdpChannel(const TransportConfig& tc, const ChannelConfig& cc, const Clock& clock)
      : config_(cc), clock_(clock) {
    port_ = spl_team_port(tc, cc.team);
    const std::uint32_t iface = ipv4(tc.interface_address, "interface_address");
    const std::uint32_t bcast = ipv4(tc.broadcast_address, "broadcast_address");
    const std::string where = "team port " + std::to_string(port_);
    // Receiver: the team port on every address (broadcasts arrive there), shared with the
    // teammates and a GameController on this host (SO_REUSEADDR: GameController3 sets it on
    // Linux; SO_REUSEPORT as well, which alone would load-balance unicast among us).
    UdpSocketOptions shared;
    shared.reuse_address = true;
    shared.reuse_port = true;
    shared.receive_buffer = 256 * 1024;
    rx_ = bound_udp_socket(htonl(INADDR_ANY), port_, shared, "spl-udp: " + where);
    // Sender: its own socket on the interface address and a port of its own, so that our own
    // broadcasts, which come back to rx_, are told by their source address and port.
    UdpSocketOptions sender;
    sender.broadcast = true;
    try {
      tx_ = bound_udp_socket(iface, 0, sender, "spl-udp: send socket on " + tc.interface_address);
    } catch (...) {
      ::close(rx_);
      throw;
    }
    sockaddr_in self{};
    socklen_t len = sizeof self;
    ::getsockname(tx_, reinterpret_cast<sockaddr*>(&self), &len);
    self_addr_ = self.sin_addr.s_addr;
    self_port_ = self.sin_port;
    dest_.sin_family = AF_INET;
    dest_.sin_addr.s_addr = bcast;
    dest_.sin_port = htons(port_);
  }

  ~SplUdpChannel() override { close(); }

  TransportStatus publish(std::span<const std::uint8_t> payload) override {
    if (closed_) return fail(TransportStatus::closed);
    if (payload.size() > kMaxTeamPayload) return fail(TransportStatus::payload_too_large);
    const ssize_t n = ::sendto(tx_, payload.data(), payload.size(), MSG_DONTWAIT,
                               reinterpret_cast<const sockaddr*>(&dest_), sizeof dest_);
    if (n != static_cast<ssize_t>(payload.size()))
      return fail(errno == EAGAIN || errno == ENOBUFS ? TransportStatus::queue_full
                                                      : TransportStatus::backend_error);
    ++counters_.published;
    counters_.bytes_published += payload.size();
    return TransportStatus::ok;
  }

  TransportStatus publish_packet(const TeamPacket& packet) override {
    return publish(packet.payload);  // only the payload is on the wire
  }

  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max) override {
    if (closed_) return 0;
    std::size_t n = 0;
    // One byte more than allowed: a longer datagram shows as oversize (MSG_TRUNC: real size).
    std::array<std::uint8_t, kMaxTeamPayload + 1> buf{};
    const std::size_t limit = std::min(max, config_.qos.inbox_capacity);
    while (n < limit) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t got = ::recvfrom(rx_, buf.data(), buf.size(), MSG_TRUNC,
                                     reinterpret_cast<sockaddr*>(&from), &len);
      if (got < 0) break;
      if (from.sin_addr.s_addr == self_addr_ && from.sin_port == self_port_) {
        ++counters_.own_samples_ignored;
        continue;
      }
      if (static_cast<std::size_t>(got) > kMaxTeamPayload) {
        ++counters_.oversize_dropped;
        continue;
      }
      ReceivedPacket rp;
      rp.packet.payload.assign(buf.begin(), buf.begin() + got);
      rp.packet.team = config_.team;  // the port says the team
      // The codec's byte 1 is the sender's player number (docs/codec.md); an empty or one-byte
      // datagram has none (0: the packet path rejects it as unexpected_sender).
      rp.packet.sender = got >= 2 ? rp.packet.payload[1] : 0;
      // No sequence on the wire: number the arrivals of each sender 1, 2, ... (the duplicate
      // filter then passes everything; the MAC's counter window catches replays when keyed).
      rp.packet.sequence = ++arrivals_[rp.packet.sender];
      rp.receive_stamp_ns = clock_.now_ns();
      rp.packet.send_stamp_ns = rp.receive_stamp_ns;  // unknown: the receive time
      ++counters_.received;
      counters_.bytes_received += static_cast<std::size_t>(got);
      out.push_back(std::move(rp));
      ++n;
    }
    return n;
  }

  bool wait(std::chrono::nanoseconds timeout) override {
    if (closed_) return false;
    pollfd p{rx_, POLLIN, 0};
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count();
    return ::poll(&p, 1, static_cast<int>(std::max<long long>(0, ms))) > 0;
  }

  int matched_peers() const override { return -1; }  // no discovery: unknown

  void close() override {
    if (closed_) return;
    closed_ = true;
    ::close(rx_);
    ::close(tx_);
  }

  ChannelCounters counters() const override { return counters_; }
  std::string backend_name() const override { return "spl-udp"; }

 private:
  TransportStatus fail(TransportStatus s) {
    ++counters_.publish_failed;
    return s;
  }

  ChannelConfig config_;
  const Clock& clock_;
  std::uint16_t port_ = 0;
  int rx_ = -1;
  int tx_ = -1;
  std::uint32_t self_addr_ = 0;  ///< network byte order
  std::uint16_t self_port_ = 0;  ///< network byte order
  sockaddr_in dest_{};
  bool closed_ = false;
  ChannelCounters counters_;
  std::map<std::uint16_t, std::uint32_t> arrivals_;
};

class SplUdpTransport final : public Transport {
 public:
  SplUdpTransport(const TransportConfig& config, const TransportContext& context)
      : config_(config), context_(context) {
    (void)ipv4(config.interface_address, "interface_address");
    (void)ipv4(config.broadcast_address, "broadcast_address");
    if (config.local_backend != "cyclonedds" && config.local_backend != "fastdds")
      throw TransportError("spl-udp transport: local_backend '" + config.local_backend +
                           "' is not a DDS backend (cyclonedds, fastdds)");
  }

  std::unique_ptr<Channel> open_channel(const ChannelConfig& config) override {
    return std::make_unique<SplUdpChannel>(config_, config, *context_.clock);
  }

  /// The local topics stay on DDS (perception, role and status between processes of one robot):
  /// a participant of local_backend, made on first use.
  std::unique_ptr<LocalChannel> open_local(const LocalChannelConfig& config) override {
    if (!local_) {
      TransportConfig dds = config_;
      dds.backend = config_.local_backend;
      local_ = make_transport(dds, context_);
    }
    return local_->open_local(config);
  }

  std::string backend_name() const override { return "spl-udp"; }

 private:
  TransportConfig config_;
  TransportContext context_;
  std::unique_ptr<Transport> local_;
};

}  // namespace

std::uint16_t spl_team_port(const TransportConfig& config, std::uint16_t team) {
  return config.team_port != 0 ? config.team_port
                               : static_cast<std::uint16_t>(kSplTeamPortBase + team);
}

namespace detail {
std::unique_ptr<Transport> make_spl_udp_transport(const TransportConfig& config,
                                                  const TransportContext& context) {
  return std::make_unique<SplUdpTransport>(config, context);
}
}  // namespace detail

}  // namespace tacit

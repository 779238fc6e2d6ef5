// The spl-udp backend (transport/spl_udp.hpp) on loopback: payload-only UDP broadcasts to the
// team port, own echoes told by the send socket's address and port, oversize datagrams dropped,
// other teams' ports not heard, the team-key authentication on top of it, and the socket helper
// it shares with the GameController input and stand-in (udp_socket.hpp). Every test case
// uses its own port (kernel-chosen free port), so parallel ctest runs do not collide.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tacit/transport/authenticated_channel.hpp"
#include "tacit/transport/clock.hpp"
#include "tacit/transport/spl_udp.hpp"
#include "tacit/transport/team_key.hpp"
#include "tacit/transport/transport.hpp"
#include "tacit/transport/udp_socket.hpp"

using namespace tacit;

namespace {

/// A UDP port that was free a moment ago (bound to port 0, then closed).
std::uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

TransportConfig spl_config(std::uint16_t port) {
  TransportConfig t;
  t.backend = "spl-udp";
  t.interface_address = "127.0.0.1";
  t.broadcast_address = "127.255.255.255";
  t.team_port = port;
  return t;
}

ChannelConfig channel(std::uint16_t team, std::uint16_t sender) {
  ChannelConfig c;
  c.team = team;
  c.sender = sender;
  return c;
}

/// A codec-like payload: byte 0 version, byte 1 sender, then `n` − 2 bytes of filler.
std::vector<std::uint8_t> payload(std::uint8_t sender, std::size_t n = 40) {
  std::vector<std::uint8_t> p(n, 0x5A);
  p[0] = 2;
  p[1] = sender;
  return p;
}

std::vector<ReceivedPacket> take_all(Channel& c, std::size_t want) {
  std::vector<ReceivedPacket> out;
  for (int i = 0; i < 100 && out.size() < want; ++i) {
    c.wait(std::chrono::milliseconds(10));
    c.take(out);
  }
  c.take(out);
  return out;
}

/// A plain socket on the team port (as the GameController binds it: SO_REUSEADDR).
struct Listener {
  int fd;
  explicit Listener(std::uint16_t port) {
    fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    a.sin_port = htons(port);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  }
  ~Listener() { ::close(fd); }
  std::vector<std::uint8_t> receive() const {
    std::vector<std::uint8_t> b(2048);
    for (int i = 0; i < 100; ++i) {
      const ssize_t n = ::recv(fd, b.data(), b.size(), 0);
      if (n >= 0) {
        b.resize(static_cast<std::size_t>(n));
        return b;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return {};
  }
  void send(std::uint16_t port, const std::vector<std::uint8_t>& bytes) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = inet_addr("127.255.255.255");
    a.sin_port = htons(port);
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
    ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
};

}  // namespace

TEST_CASE("spl-udp: the payload alone is broadcast on the team port, every robot hears it") {
  const std::uint16_t port = free_port();
  SystemClock clock;
  auto transport = make_transport(spl_config(port), TransportContext{&clock, nullptr});
  CHECK(transport->backend_name() == "spl-udp");
  auto a = transport->open_channel(channel(5, 1));
  auto b = transport->open_channel(channel(5, 2));
  auto c = transport->open_channel(channel(5, 3));
  Listener gc(port);  // the GameController's view of the wire
  const auto p = payload(1, 128);
  REQUIRE(a->publish(p) == TransportStatus::ok);
  for (Channel* ch : {b.get(), c.get()}) {
    const auto got = take_all(*ch, 1);
    REQUIRE(got.size() == 1);
    CHECK(got[0].packet.payload == p);
    CHECK(got[0].packet.team == 5);
    CHECK(got[0].packet.sender == 1);  // the payload's byte 1
    CHECK(got[0].packet.sequence == 1);
  }
  CHECK(gc.receive() == p);  // exactly the payload: no header, no framing
  // Its own broadcast came back to a and was dropped as its own.
  CHECK(take_all(*a, 1).empty());
  CHECK(a->counters().own_samples_ignored == 1);
  CHECK(a->counters().published == 1);
  CHECK(a->counters().bytes_published == 128);
  CHECK(a->matched_peers() == -1);
  // The next one from the same sender is numbered 2 by each receiver.
  REQUIRE(a->publish(payload(1)) == TransportStatus::ok);
  CHECK(take_all(*b, 1).at(0).packet.sequence == 2);
}

TEST_CASE("spl-udp: oversize sends are refused, oversize datagrams dropped and counted") {
  const std::uint16_t port = free_port();
  SystemClock clock;
  auto transport = make_transport(spl_config(port), TransportContext{&clock, nullptr});
  auto a = transport->open_channel(channel(5, 1));
  CHECK(a->publish(payload(2, 129)) == TransportStatus::payload_too_large);
  CHECK(a->counters().publish_failed == 1);
  Listener other(free_port());
  other.send(port, std::vector<std::uint8_t>(300, 1));
  other.send(port, std::vector<std::uint8_t>{});  // empty: sender 0, delivered for the path
  const auto got = take_all(*a, 1);
  REQUIRE(got.size() == 1);
  CHECK(got[0].packet.payload.empty());
  CHECK(got[0].packet.sender == 0);
  CHECK(a->counters().oversize_dropped == 1);
  a->close();
  CHECK(a->publish(payload(1)) == TransportStatus::closed);
}

TEST_CASE("spl-udp: another team's port is not heard") {
  const std::uint16_t port5 = free_port();
  std::uint16_t port6 = free_port();
  if (port6 == port5) port6 = static_cast<std::uint16_t>(port5 + 1);
  SystemClock clock;
  auto t5 = make_transport(spl_config(port5), TransportContext{&clock, nullptr});
  auto t6 = make_transport(spl_config(port6), TransportContext{&clock, nullptr});
  auto a = t5->open_channel(channel(5, 1));
  auto b = t5->open_channel(channel(5, 2));
  auto x = t6->open_channel(channel(6, 1));
  REQUIRE(x->publish(payload(1)) == TransportStatus::ok);
  REQUIRE(a->publish(payload(1)) == TransportStatus::ok);
  CHECK(take_all(*b, 1).size() == 1);  // a's only
  CHECK(take_all(*b, 1).empty());
}

TEST_CASE("spl-udp: the default port is 10000 + team") {
  TransportConfig t;
  CHECK(spl_team_port(t, 33) == 10033);
  t.team_port = 40000;
  CHECK(spl_team_port(t, 33) == 40000);
  t.broadcast_address = "10.0.255.2555";
  SystemClock clock;
  t.backend = "spl-udp";
  CHECK_THROWS_AS(make_transport(t, TransportContext{&clock, nullptr}), TransportError);
}

TEST_CASE("spl-udp: authenticated packets pass and the tag covers the sender byte") {
  const std::uint16_t port = free_port();
  SystemClock clock;
  auto transport = make_transport(spl_config(port), TransportContext{&clock, nullptr});
  TeamKey key;
  key.bytes.fill(7);
  AuthChannelOptions o1;
  o1.team = 5;
  o1.sender = 1;
  AuthChannelOptions o2 = o1;
  o2.sender = 2;
  AuthenticatedChannel a(transport->open_channel(channel(5, 1)), key, clock, o1);
  AuthenticatedChannel b(transport->open_channel(channel(5, 2)), key, clock, o2);
  Listener gc(port);
  const auto p = payload(1, kMaxAuthenticatedPayload);
  REQUIRE(a.publish(p) == TransportStatus::ok);
  const auto got = take_all(b, 1);
  REQUIRE(got.size() == 1);
  CHECK(got[0].packet.payload == p);
  CHECK(got[0].packet.sender == 1);
  CHECK(gc.receive().size() == kMaxTeamPayload);  // 112 + counter + tag on the wire
  // A forger rewriting the sender byte of a captured packet fails the tag.
  REQUIRE(a.publish(p) == TransportStatus::ok);
  auto forged = gc.receive();
  REQUIRE(forged.size() == kMaxTeamPayload);
  forged[1] = 3;
  Listener other(free_port());
  other.send(port, forged);
  CHECK(take_all(b, 2).size() == 1);  // the real second packet only
  CHECK(b.auth_counters().rejected_bad_mac == 1);
}

TEST_CASE("bound_udp_socket: bound to the port asked for, a taken port refused by name") {
  const std::uint32_t loopback = htonl(INADDR_LOOPBACK);
  const int any = bound_udp_socket(loopback, 0, {}, "test socket");
  const std::uint16_t port = bound_udp_port(any);
  CHECK(port != 0);
  // Without SO_REUSEADDR a second socket on the same address and port is refused, the error
  // naming the socket; with it on both, the port is shared.
  try {
    bound_udp_socket(loopback, port, {}, "second socket");
    FAIL("the second bind succeeded");
  } catch (const TransportError& e) {
    CHECK(std::string(e.what()).rfind("second socket: bind: ", 0) == 0);
  }
  ::close(any);
  UdpSocketOptions shared;
  shared.reuse_address = true;
  const int first = bound_udp_socket(loopback, port, shared, "first");
  const int second = bound_udp_socket(loopback, port, shared, "second");
  CHECK(bound_udp_port(first) == port);
  CHECK(bound_udp_port(second) == port);
  ::close(first);
  ::close(second);
  CHECK(bound_udp_port(-1) == 0);
}

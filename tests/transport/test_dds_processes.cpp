// Two real processes on loopback: this test process opens one backend, tacit-transport-peer
// opens the same or the other one. Every vendor pair, both directions: payload bytes, sequence,
// sender, team, stamp and flags intact; own samples dropped, never echoed back; a peer that
// publishes with our own team+sender is heard (own echoes are told by the writer, not the ids).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "dds_test_util.hpp"
#include "payload_pattern.hpp"
#include "peer_process.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;
using namespace std::chrono_literals;
using tacit::test::channel_config;
using tacit::test::dds_config;
using tacit::test::Peer;
using tacit::test::PeerArgs;

namespace {

constexpr std::uint32_t kBase = 30;  // domains 30..43
std::uint32_t domain(std::uint32_t n) {
  return tacit::test::domain_id(kBase, n);
}

constexpr std::uint16_t kTeam = 7;
constexpr std::uint16_t kUs = 1;
constexpr std::uint16_t kPeer = 2;
constexpr std::uint32_t kProbeBase = 1'000'000;  // sequence numbers of handshake probes

/// Publishes probes until the first echo returns (both directions matched, late-joiner effects
/// over). Returns how many probes were sent; 0 if nothing came back within `timeout`.
std::uint32_t handshake(Channel& ch, const Clock& clock, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint32_t probes = 0;
  std::vector<ReceivedPacket> got;
  while (std::chrono::steady_clock::now() < deadline) {
    TeamPacket probe;
    probe.team = kTeam;
    probe.sender = kUs;
    probe.sequence = kProbeBase + probes;
    probe.send_stamp_ns = clock.now_ns();
    probe.payload = {0xEE};
    if (ch.publish_packet(probe) == TransportStatus::ok) ++probes;
    if (ch.wait(50ms) && ch.take(got) > 0) {
      // Let late probe echoes arrive, then drop them.
      std::this_thread::sleep_for(200ms);
      ch.take(got);
      return probes;
    }
  }
  return 0;
}

/// This process (`local`) sends `n` pattern packets through an echo peer (`remote`) and checks
/// every echo. Reliable: exactly n echoes. Best-effort: at least `min_fraction` of them.
void check_echo(const std::string& local, const std::string& remote, std::uint32_t dom,
                bool reliable, std::uint32_t n, double min_fraction) {
  SteadyClock clock;
  auto t = make_transport(dds_config(local, dom), {&clock, nullptr});
  auto ch = t->open_channel(channel_config(kTeam, kUs, reliable));

  PeerArgs args;
  args.transport = remote;
  args.domain = dom;
  args.mode = "echo";
  args.team = kTeam;
  args.sender = kPeer;
  args.reliable = reliable;
  Peer peer(args);
  INFO("local " << local << ", peer " << remote << ", domain " << dom);
  REQUIRE(peer.ready());
  REQUIRE(tacit::test::eventually([&] { return ch->matched_peers() == 1; }));
  const std::uint32_t probes = handshake(*ch, clock, 20000ms);
  REQUIRE(probes > 0);

  std::map<std::uint32_t, TimeNs> sent_stamp;
  for (std::uint32_t i = 0; i < n; ++i) {
    TeamPacket p;
    p.team = kTeam;
    p.sender = kUs;
    p.sequence = i;
    p.send_stamp_ns = clock.now_ns();
    p.flags = (i % 3 == 0) ? kPacketTruncated : 0;
    p.payload = tacit::test::pattern_payload(kUs, i, kMaxTeamPayload);
    REQUIRE(ch->publish_packet(p) == TransportStatus::ok);
    sent_stamp[i] = p.send_stamp_ns;
    if (!reliable) std::this_thread::sleep_for(1ms);  // no burst loss in socket buffers
  }

  std::vector<ReceivedPacket> got;
  std::map<std::uint32_t, int> echoes;
  std::size_t bad = 0, full_size = 0;
  const auto deadline = std::chrono::steady_clock::now() + (reliable ? 20000ms : 3000ms);
  while (echoes.size() < n && std::chrono::steady_clock::now() < deadline) {
    if (!ch->wait(20ms)) continue;
    got.clear();
    ch->take(got);
    for (const auto& r : got) {
      const auto& p = r.packet;
      if (p.sequence >= kProbeBase) continue;  // a late probe echo
      ++echoes[p.sequence];
      const bool ok = p.team == kTeam && p.sender == kPeer && p.sequence < n &&
                      p.send_stamp_ns == sent_stamp[p.sequence] &&
                      p.flags == ((p.sequence % 3 == 0) ? kPacketTruncated : 0) &&
                      p.payload == tacit::test::pattern_payload(kUs, p.sequence, kMaxTeamPayload);
      if (!ok) ++bad;
      if (p.payload.size() == kMaxTeamPayload) ++full_size;
      CHECK(r.receive_stamp_ns >= p.send_stamp_ns);
    }
  }
  CHECK(bad == 0);
  for (const auto& [seq, count] : echoes) CHECK(count == 1);  // no duplicates, no echo loops
  if (reliable) {
    CHECK(echoes.size() == n);
  } else {
    CHECK(static_cast<double>(echoes.size()) >= min_fraction * n);
  }
  CHECK(full_size > 0);  // 128-byte payloads made the round trip

  // The 129th byte never leaves this process.
  CHECK(ch->publish(std::vector<std::uint8_t>(kMaxTeamPayload + 1, 1)) ==
        TransportStatus::payload_too_large);

  // Our own writes came back to our own reader and were dropped there.
  REQUIRE(tacit::test::eventually([&] { return ch->counters().own_samples_ignored == probes + n; },
                                  5000ms));
  const auto result = peer.stop_and_result();
  INFO("peer error: " << peer.error() << " result: " << result.dump());
  REQUIRE(result.contains("echoed"));
  CHECK(result["backend"] == remote);
  CHECK(result["echo_failed"] == 0);
  // Every packet the peer took was from us, and it echoed each once...
  CHECK(result["senders"] == nlohmann::json::array({kUs}));
  CHECK(result["echoed"] == result["received"]);
  // ...while its own echoes came back to it and were dropped, not echoed again.
  CHECK(result["own_samples_ignored"] == result["echoed"]);
  if (reliable) CHECK(result["received"].get<std::uint64_t>() >= n);
  const auto c = ch->counters();
  CHECK(c.received >= echoes.size());
  CHECK(c.received <= result["echoed"].get<std::uint64_t>());
}

/// The peer (`remote`) publishes `n` pattern packets with publish(); this process (`local`)
/// receives them in order with the peer's sequence numbers 0..n-1.
void check_one_way(const std::string& local, const std::string& remote, std::uint32_t dom) {
  constexpr std::uint32_t n = 40;
  constexpr std::uint16_t kTeam4 = 4, kSender3 = 3;
  SteadyClock clock;
  auto t = make_transport(dds_config(local, dom), {&clock, nullptr});
  auto ch = t->open_channel(channel_config(kTeam4, kUs, true));

  PeerArgs args;
  args.transport = remote;
  args.domain = dom;
  args.mode = "send";
  args.team = kTeam4;
  args.sender = kSender3;
  args.reliable = true;
  args.count = n;
  args.interval_us = 500;
  args.wait_go = true;
  Peer peer(args);
  INFO("local " << local << ", peer " << remote << ", domain " << dom);
  REQUIRE(peer.ready());
  REQUIRE(peer.wait_for("MATCHED", 20000ms));
  REQUIRE(tacit::test::eventually([&] { return ch->matched_peers() == 1; }));
  REQUIRE(peer.process().write_line("GO"));
  REQUIRE(peer.wait_for("SENT", 20000ms) == std::optional<std::string>(" 40"));

  std::vector<ReceivedPacket> got;
  REQUIRE(tacit::test::collect(*ch, got, n) == n);
  std::size_t empty = 0, full = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto& p = got[i].packet;
    CHECK(p.sequence == i);
    CHECK(p.sender == kSender3);
    CHECK(p.team == kTeam4);
    CHECK(p.flags == 0);
    CHECK(p.payload == tacit::test::pattern_payload(kSender3, i, kMaxTeamPayload));
    empty += p.payload.empty();
    full += p.payload.size() == kMaxTeamPayload;
  }
  CHECK(empty > 0);
  CHECK(full > 0);
  const auto result = peer.stop_and_result();
  INFO("peer error: " << peer.error() << " result: " << result.dump());
  REQUIRE(result.contains("sent"));
  CHECK(result["sent"] == n);
  CHECK(result["published"] == n);
  CHECK(result["bytes_received"] == 0);
  CHECK(result["own_samples_ignored"] == n);
  CHECK(ch->counters().received == n);
}

/// A peer process (`remote`) publishes with this channel's own team+sender (a forger, or a second
/// robot configured with our number): this process (`local`) delivers all of its packets, while
/// its own writes are still dropped as its own echoes. The same holds at the peer: our packets
/// carry its ids and it delivers them.
///
/// Our packets go out one at a time until the peer has heard `m` of them: a volatile reader that
/// is matched but has not yet had its first heartbeat from our writer takes what it was sent
/// before as history and drops it (seen under ASan on a loaded 2-core machine), so a fixed burst
/// right after matching may be lost whole. What is exact: every packet the peer heard from us is
/// counted as received, none as its own.
void check_own_id_from_peer(const std::string& local, const std::string& remote,
                            std::uint32_t dom) {
  constexpr std::uint32_t n = 20, m = 5;
  constexpr std::uint16_t kTeam4 = 4;
  SteadyClock clock;
  auto t = make_transport(dds_config(local, dom), {&clock, nullptr});
  auto ch = t->open_channel(channel_config(kTeam4, kUs, true));

  PeerArgs args;
  args.transport = remote;
  args.domain = dom;
  args.mode = "send";
  args.team = kTeam4;
  args.sender = kUs;  // our own id
  args.reliable = true;
  args.count = n;
  args.interval_us = 500;
  args.wait_go = true;
  Peer peer(args);
  INFO("local " << local << ", peer " << remote << ", domain " << dom);
  REQUIRE(peer.ready());
  REQUIRE(peer.wait_for("MATCHED", 20000ms));
  REQUIRE(tacit::test::eventually([&] { return ch->matched_peers() == 1; }));
  REQUIRE(peer.process().write_line("GO"));
  REQUIRE(peer.wait_for("SENT", 20000ms) == std::optional<std::string>(" 20"));

  std::vector<ReceivedPacket> got;
  REQUIRE(tacit::test::collect(*ch, got, n) == n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto& p = got[i].packet;
    CHECK(p.sequence == i);
    CHECK(p.team == kTeam4);
    CHECK(p.sender == kUs);
    CHECK(p.payload == tacit::test::pattern_payload(kUs, i, kMaxTeamPayload));
  }

  std::uint64_t published = 0, heard = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20000ms;
  while (heard < m && std::chrono::steady_clock::now() < deadline) {
    REQUIRE(ch->publish(std::vector<std::uint8_t>{0xEE, static_cast<std::uint8_t>(published)}) ==
            TransportStatus::ok);
    ++published;
    while (const auto line = peer.wait_for("HEARD ", 200ms)) heard = std::stoull(*line);
  }
  INFO("published " << published << ", heard " << heard);
  REQUIRE(heard >= m);
  REQUIRE(tacit::test::eventually([&] { return ch->counters().own_samples_ignored == published; },
                                  5000ms));
  const auto result = peer.stop_and_result();
  INFO("peer error: " << peer.error() << " result: " << result.dump());
  REQUIRE(result.contains("sent"));
  CHECK(result["sent"] == n);
  CHECK(result["own_samples_ignored"] == n);  // its own writes only
  CHECK(result["received"] == heard);         // ours, although they carry its team+sender
  CHECK(result["received"] <= published);
  CHECK(result["inbox_overflow"] == 0);
  const auto c = ch->counters();
  CHECK(c.received == n);
  CHECK(c.own_samples_ignored == published);
  CHECK(c.published == published);
}

}  // namespace

#ifdef TACIT_HAVE_CYCLONEDDS
TEST_CASE("cyclonedds <-> cyclonedds: echo through another process / reliable") {
  check_echo("cyclonedds", "cyclonedds", domain(0), true, 60, 1.0);
}
TEST_CASE("cyclonedds -> cyclonedds: publish() from another process / in order") {
  check_one_way("cyclonedds", "cyclonedds", domain(1));
}
TEST_CASE("cyclonedds <-> cyclonedds: a peer publishing with our own team+sender is heard") {
  check_own_id_from_peer("cyclonedds", "cyclonedds", domain(12));
}
#endif

#ifdef TACIT_HAVE_FASTDDS
TEST_CASE("fastdds <-> fastdds: echo through another process / reliable") {
  check_echo("fastdds", "fastdds", domain(2), true, 60, 1.0);
}
TEST_CASE("fastdds -> fastdds: publish() from another process / in order") {
  check_one_way("fastdds", "fastdds", domain(3));
}
TEST_CASE("fastdds <-> fastdds: a peer publishing with our own team+sender is heard") {
  check_own_id_from_peer("fastdds", "fastdds", domain(13));
}
#endif

#if defined(TACIT_HAVE_CYCLONEDDS) && defined(TACIT_HAVE_FASTDDS)
TEST_CASE("mixed: fastdds here / cyclonedds peer echoes (fastdds -> cyclonedds -> fastdds)") {
  check_echo("fastdds", "cyclonedds", domain(4), true, 60, 1.0);
}
TEST_CASE("mixed: cyclonedds here / fastdds peer echoes (cyclonedds -> fastdds -> cyclonedds)") {
  check_echo("cyclonedds", "fastdds", domain(5), true, 60, 1.0);
}
TEST_CASE("mixed: cyclonedds peer publishes / fastdds receives") {
  check_one_way("fastdds", "cyclonedds", domain(6));
}
TEST_CASE("mixed: fastdds peer publishes / cyclonedds receives") {
  check_one_way("cyclonedds", "fastdds", domain(7));
}
TEST_CASE("mixed best-effort: fastdds here / cyclonedds echo peer / at least 90% back intact") {
  check_echo("fastdds", "cyclonedds", domain(8), false, 100, 0.9);
}
TEST_CASE("mixed best-effort: cyclonedds here / fastdds echo peer / at least 90% back intact") {
  check_echo("cyclonedds", "fastdds", domain(9), false, 100, 0.9);
}
#endif

#if defined(TACIT_HAVE_CYCLONEDDS) && defined(TACIT_HAVE_FASTDDS)
TEST_CASE(
    "the vendors' environment configuration (CYCLONEDDS_URI / Fast DDS profiles) is ignored") {
  // Both point at an interface that does not exist; this process and the peer (which inherits
  // the environment) would not find each other if either vendor used them.
  const auto dir = std::filesystem::temp_directory_path();
  const auto fast_xml = dir / ("tacit-env-fastdds." + std::to_string(::getpid()) + ".xml");
  std::ofstream(fast_xml)
      << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
         "<profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
         "<transport_descriptors><transport_descriptor><transport_id>bad</transport_id>"
         "<type>UDPv4</type><interfaceWhiteList><address>10.254.254.254</address>"
         "</interfaceWhiteList></transport_descriptor></transport_descriptors>"
         "<participant profile_name=\"bad\" is_default_profile=\"true\"><rtps>"
         "<useBuiltinTransports>false</useBuiltinTransports><userTransports>"
         "<transport_id>bad</transport_id></userTransports></rtps></participant></profiles>\n";
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", fast_xml.c_str(), 1);
  ::setenv("CYCLONEDDS_URI",
           "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
           "address=\"10.254.254.254\"/></Interfaces></General></Domain></CycloneDDS>",
           1);
  check_one_way("fastdds", "cyclonedds", domain(10));
  check_one_way("cyclonedds", "fastdds", domain(11));
  std::filesystem::remove(fast_xml);
}
#endif

// AuthenticatedChannel over the inproc transport: round trip, wire format (known answer), foreign
// key, forged and truncated packets, duplicates and replays, reordering, sender and receiver
// restarts, clock skew, the sender table bound, wait() and the counters.
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "tacit/transport/authenticated_channel.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;

namespace {

constexpr std::uint16_t kTeam = 5;
constexpr TimeNs kSecond = 1'000'000'000;

TeamKey test_key(std::uint8_t first = 1) {
  TeamKey k;
  std::iota(k.bytes.begin(), k.bytes.end(), first);
  return k;
}

/// One team on one inproc bus. The bus clock is also the counter clock (starts at 1000 s).
struct Net {
  ManualClock clock{1000 * kSecond};
  InprocBus bus;
  std::unique_ptr<Transport> transport = make_inproc_transport({}, {&clock, &bus});

  std::unique_ptr<Channel> raw(std::uint16_t sender, std::uint16_t team = kTeam) {
    ChannelConfig c;
    c.team = team;
    c.sender = sender;
    return transport->open_channel(c);
  }
  std::unique_ptr<AuthenticatedChannel> auth(std::uint16_t sender, const TeamKey& key,
                                             const Clock* counter_clock = nullptr,
                                             AuthChannelOptions o = {}) {
    o.team = kTeam;
    o.sender = sender;
    return std::make_unique<AuthenticatedChannel>(raw(sender), key,
                                                  counter_clock ? *counter_clock : clock, o);
  }
};

std::vector<std::uint8_t> bytes(std::size_t n, std::uint8_t first = 1) {
  std::vector<std::uint8_t> v(n);
  std::iota(v.begin(), v.end(), first);
  return v;
}

std::vector<ReceivedPacket> take_all(Channel& c) {
  std::vector<ReceivedPacket> out;
  c.take(out);
  return out;
}

}  // namespace

TEST_CASE("auth round trip strips the trailer and keeps the header") {
  Net net;
  auto alice = net.auth(1, test_key());
  auto bob = net.auth(2, test_key());
  CHECK(alice->backend_name() == "auth(inproc)");

  REQUIRE(alice->publish(bytes(50)) == TransportStatus::ok);
  REQUIRE(alice->publish(bytes(kMaxAuthenticatedPayload)) == TransportStatus::ok);
  REQUIRE(alice->publish({}) == TransportStatus::ok);  // an empty payload is signed too
  CHECK(alice->publish(bytes(kMaxAuthenticatedPayload + 1)) == TransportStatus::payload_too_large);

  const auto got = take_all(*bob);
  REQUIRE(got.size() == 3);
  CHECK(got[0].packet.payload == bytes(50));
  CHECK(got[0].packet.team == kTeam);
  CHECK(got[0].packet.sender == 1);
  CHECK(got[0].packet.sequence == 0);
  CHECK(got[0].packet.send_stamp_ns == 1000 * kSecond);
  CHECK(got[1].packet.payload == bytes(kMaxAuthenticatedPayload));
  CHECK(got[1].packet.sequence == 1);
  CHECK(got[2].packet.payload.empty());

  const AuthCounters a = alice->auth_counters();
  CHECK(a.sent == 3);
  CHECK(a.refused_too_large == 1);
  const ChannelCounters ac = alice->counters();
  CHECK(ac.published == 3);
  CHECK(ac.publish_failed == 1);
  CHECK(ac.bytes_published == 50 + kMaxAuthenticatedPayload);
  const AuthCounters b = bob->auth_counters();
  CHECK(b.received == 3);
  CHECK(b.accepted == 3);
  CHECK(b.accepted_late == 0);
  CHECK(bob->counters().received == 3);
  CHECK(bob->counters().bytes_received == 50 + kMaxAuthenticatedPayload);
  CHECK(bob->sender_count() == 1);
  CHECK(kAuthTrailerBytes == 16);
  CHECK(kMaxAuthenticatedPayload == 112);
}

TEST_CASE("auth wire format is payload then counter then truncated HMAC-SHA-256") {
  Net net;
  auto tap = net.raw(9);
  auto alice = net.auth(1, test_key());
  REQUIRE(alice->publish(std::vector<std::uint8_t>{1, 2, 3}) == TransportStatus::ok);
  const auto got = take_all(*tap);
  REQUIRE(got.size() == 1);
  // Computed independently (Python hmac): key 01..20, team 5, sender 1, counter 10^9 µs.
  const std::vector<std::uint8_t> expected{1,    2,    3,    0x00, 0xca, 0x9a, 0x3b,
                                           0x00, 0x00, 0x00, 0x00, 0x64, 0x5e, 0xea,
                                           0xb9, 0x30, 0xbe, 0x48, 0x82};
  CHECK(got[0].packet.payload == expected);
}

TEST_CASE("auth counters keep increasing within one microsecond and across a sender restart") {
  Net net;
  auto tap = net.raw(9);
  auto bob = net.auth(2, test_key());
  {
    auto alice = net.auth(1, test_key());
    for (int i = 0; i < 3; ++i) REQUIRE(alice->publish(bytes(4)) == TransportStatus::ok);
  }
  // The sender's process restarts one second later: new channel, new inproc sequence (0 again);
  // its counter clock went on, so its counters are ahead of what bob saw.
  net.clock.advance(kSecond);
  auto alice = net.auth(1, test_key());
  REQUIRE(alice->publish(bytes(4)) == TransportStatus::ok);

  const auto raw = take_all(*tap);
  REQUIRE(raw.size() == 4);
  auto counter = [](const ReceivedPacket& r) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | r.packet.payload[4 + i];
    return v;
  };
  CHECK(counter(raw[0]) == 1'000'000'000);
  CHECK(counter(raw[1]) == 1'000'000'001);  // same clock reading: last + 1
  CHECK(counter(raw[2]) == 1'000'000'002);
  CHECK(counter(raw[3]) == 1'001'000'000);
  CHECK(raw[3].packet.sequence == 0);

  CHECK(take_all(*bob).size() == 4);
  CHECK(bob->auth_counters().accepted == 4);
  CHECK(bob->auth_counters().rejected_duplicate == 0);
}

TEST_CASE("auth rejects packets signed with a foreign key as bad_mac") {
  Net net;
  auto alice = net.auth(1, test_key());
  auto mallory = net.auth(3, test_key(100));
  auto bob = net.auth(2, test_key());
  REQUIRE(mallory->publish(bytes(20)) == TransportStatus::ok);
  REQUIRE(alice->publish(bytes(20)) == TransportStatus::ok);
  REQUIRE(mallory->publish(bytes(20)) == TransportStatus::ok);

  const auto got = take_all(*bob);
  REQUIRE(got.size() == 1);
  CHECK(got[0].packet.sender == 1);
  const AuthCounters b = bob->auth_counters();
  CHECK(b.received == 3);
  CHECK(b.accepted == 1);
  CHECK(b.rejected_bad_mac == 2);
  CHECK(bob->sender_count() == 1);  // a rejected sender gets no window
}

TEST_CASE("auth rejects forged packets - every flipped bit and changed team or sender") {
  Net net;
  auto eve = net.raw(9);
  auto alice = net.auth(1, test_key());
  auto bob = net.auth(2, test_key());
  REQUIRE(alice->publish(bytes(30)) == TransportStatus::ok);
  const auto captured = take_all(*eve);
  REQUIRE(captured.size() == 1);
  const TeamPacket original = captured[0].packet;
  REQUIRE(original.payload.size() == 30 + kAuthTrailerBytes);

  std::size_t forged = 0;
  for (std::size_t byte = 0; byte < original.payload.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      TeamPacket p = original;
      p.payload[byte] ^= static_cast<std::uint8_t>(1u << bit);
      REQUIRE(eve->publish_packet(p) == TransportStatus::ok);
      ++forged;
    }
  }
  TeamPacket other_sender = original;
  other_sender.sender = 3;  // claims another robot sent it
  TeamPacket other_team = original;
  other_team.team = kTeam + 1;
  TeamPacket truncated = original;
  truncated.payload.pop_back();
  truncated.flags = kPacketTruncated;
  TeamPacket extended = original;
  extended.payload.push_back(0);
  for (const TeamPacket* p : {&other_sender, &other_team, &truncated, &extended}) {
    REQUIRE(eve->publish_packet(*p) == TransportStatus::ok);
    ++forged;
  }

  const auto got = take_all(*bob);
  REQUIRE(got.size() == 1);  // only the original
  CHECK(got[0].packet.payload == bytes(30));
  const AuthCounters b = bob->auth_counters();
  CHECK(b.received == 1 + forged);
  CHECK(b.rejected_bad_mac == forged);
  CHECK(b.accepted == 1);
}

TEST_CASE("auth rejects payloads too short for a trailer") {
  Net net;
  auto eve = net.raw(9);
  auto bob = net.auth(2, test_key());
  REQUIRE(eve->publish({}) == TransportStatus::ok);
  REQUIRE(eve->publish(bytes(kAuthTrailerBytes - 1)) == TransportStatus::ok);
  REQUIRE(eve->publish(bytes(kAuthTrailerBytes)) == TransportStatus::ok);  // long enough, forged
  CHECK(take_all(*bob).empty());
  CHECK(bob->auth_counters().rejected_too_short == 2);
  CHECK(bob->auth_counters().rejected_bad_mac == 1);
}

TEST_CASE("auth rejects duplicates and replays and accepts reordered packets") {
  Net net;
  auto eve = net.raw(9);
  auto alice = net.auth(1, test_key());
  // Bob is not on the bus yet: eve alone hears alice's first four packets, sent 10 ms apart
  // (their counters are 10 000 µs apart: the window keeps counters, not numbers below the top).
  for (int i = 0; i < 4; ++i) {
    REQUIRE(alice->publish(bytes(8, static_cast<std::uint8_t>(i))) == TransportStatus::ok);
    net.clock.advance(10'000'000);
  }
  auto captured = take_all(*eve);
  REQUIRE(captured.size() == 4);
  auto bob = net.auth(2, test_key());

  // Eve delivers them out of order: 0, 3, 1, 2 → all new to bob (1 and 2 late, in the window).
  for (int i : {0, 3, 1, 2})
    REQUIRE(eve->publish_packet(captured[i].packet) == TransportStatus::ok);
  auto got = take_all(*bob);
  REQUIRE(got.size() == 4);
  CHECK(got[0].packet.payload == bytes(8, 0));
  CHECK(got[1].packet.payload == bytes(8, 3));
  CHECK(got[2].packet.payload == bytes(8, 1));
  CHECK(bob->auth_counters().accepted_late == 2);

  // Replayed as they are (also with new sequence/stamp, which the tag does not cover): duplicates.
  TeamPacket restamped = captured[0].packet;
  restamped.sequence = 77;
  restamped.send_stamp_ns += kSecond;
  REQUIRE(eve->publish_packet(captured[1].packet) == TransportStatus::ok);
  REQUIRE(eve->publish_packet(restamped) == TransportStatus::ok);
  CHECK(take_all(*bob).empty());
  CHECK(bob->auth_counters().rejected_duplicate == 2);

  // 70 more packets later, packet 0 is older than bob's window: a replay.
  for (int i = 0; i < 70; ++i) REQUIRE(alice->publish(bytes(8)) == TransportStatus::ok);
  CHECK(take_all(*bob).size() == 70);
  REQUIRE(eve->publish_packet(captured[0].packet) == TransportStatus::ok);
  CHECK(take_all(*bob).empty());
  const AuthCounters b = bob->auth_counters();
  CHECK(b.rejected_replay == 1);
  CHECK(b.rejected_duplicate == 2);
  CHECK(b.accepted == 74);
  CHECK(b.received == 77);
  CHECK(b.rejected_bad_mac == 0);

  // A receiver that has seen packet 3 first takes the older packet 0 for a replay: below the
  // lowest counter it keeps (a packet overtaken before the receiver knew its sender is lost).
  auto carol = net.auth(3, test_key());
  REQUIRE(eve->publish_packet(captured[3].packet) == TransportStatus::ok);
  REQUIRE(eve->publish_packet(captured[0].packet) == TransportStatus::ok);
  CHECK(take_all(*carol).size() == 1);
  CHECK(carol->auth_counters().rejected_replay == 1);
}

TEST_CASE("auth skew check protects a restarted receiver from old captures") {
  Net net;
  auto eve = net.raw(9);
  auto alice = net.auth(1, test_key());
  REQUIRE(alice->publish(bytes(8)) == TransportStatus::ok);
  const auto captured = take_all(*eve);
  REQUIRE(captured.size() == 1);
  net.clock.advance(10 * kSecond);

  // A receiver that has just started has no window for alice: without the skew check the
  // 10 s old capture is accepted (the documented limit) ...
  auto fresh = net.auth(2, test_key());
  // ... with max_skew 1 s it is rejected.
  AuthChannelOptions strict;
  strict.max_skew_ns = kSecond;
  auto careful = net.auth(3, test_key(), nullptr, strict);
  REQUIRE(eve->publish_packet(captured[0].packet) == TransportStatus::ok);
  CHECK(take_all(*fresh).size() == 1);
  CHECK(take_all(*careful).empty());
  CHECK(careful->auth_counters().rejected_skew == 1);
  CHECK(careful->sender_count() == 0);

  // A sender whose clock is 0.5 s behind or ahead passes; 2 s ahead does not.
  ManualClock behind(net.clock.now_ns() - kSecond / 2);
  ManualClock ahead(net.clock.now_ns() + 2 * kSecond);
  auto slow = net.auth(4, test_key(), &behind);
  auto fast = net.auth(5, test_key(), &ahead);
  REQUIRE(slow->publish(bytes(8)) == TransportStatus::ok);
  REQUIRE(fast->publish(bytes(8)) == TransportStatus::ok);
  const auto got = take_all(*careful);
  REQUIRE(got.size() == 1);
  CHECK(got[0].packet.sender == 4);
  CHECK(careful->auth_counters().rejected_skew == 2);
}

TEST_CASE("auth bounds the sender table") {
  Net net;
  AuthChannelOptions o;
  o.max_senders = 1;
  auto bob = net.auth(2, test_key(), nullptr, o);
  auto alice = net.auth(1, test_key());
  auto carol = net.auth(3, test_key());
  REQUIRE(alice->publish(bytes(8)) == TransportStatus::ok);
  REQUIRE(carol->publish(bytes(8)) == TransportStatus::ok);
  REQUIRE(alice->publish(bytes(8)) == TransportStatus::ok);
  const auto got = take_all(*bob);
  REQUIRE(got.size() == 2);
  CHECK(got[0].packet.sender == 1);
  CHECK(got[1].packet.sender == 1);
  CHECK(bob->auth_counters().rejected_table_full == 1);
}

TEST_CASE("auth take honours max and wait reports only accepted packets") {
  Net net;
  auto eve = net.raw(9);
  auto alice = net.auth(1, test_key());
  auto bob = net.auth(2, test_key());
  CHECK_FALSE(bob->wait(std::chrono::milliseconds(0)));
  REQUIRE(eve->publish(bytes(40)) == TransportStatus::ok);  // garbage
  CHECK_FALSE(bob->wait(std::chrono::milliseconds(0)));
  CHECK(bob->auth_counters().rejected_bad_mac == 1);

  for (int i = 0; i < 5; ++i) REQUIRE(alice->publish(bytes(8)) == TransportStatus::ok);
  CHECK(bob->wait(std::chrono::milliseconds(0)));
  std::vector<ReceivedPacket> out;
  CHECK(bob->take(out, 2) == 2);
  CHECK(bob->take(out, 2) == 2);
  CHECK(bob->take(out, 2) == 1);
  CHECK(bob->take(out, 2) == 0);
  REQUIRE(out.size() == 5);
  for (std::size_t i = 0; i < out.size(); ++i) CHECK(out[i].packet.sequence == i);
  CHECK(bob->auth_counters().accepted == 5);
  CHECK(bob->matched_peers() == 2);
}

TEST_CASE("auth after close returns closed and counts inner_failed") {
  Net net;
  auto alice = net.auth(1, test_key());
  alice->close();
  CHECK(alice->publish(bytes(8)) == TransportStatus::closed);
  CHECK(alice->auth_counters().inner_failed == 1);
  CHECK(alice->counters().publish_failed == 1);
  CHECK_THROWS_AS(AuthenticatedChannel(nullptr, test_key(), net.clock, {}), TransportError);

  const auto list = counters_as_list(alice->auth_counters());
  REQUIRE(list.size() == 12);
  CHECK(list[0].first == "sent");
  CHECK(list[2].first == "inner_failed");
  CHECK(list[2].second == 1);
  CHECK(list[7].first == "rejected_bad_mac");
  CHECK(list[11].first == "rejected_table_full");
}

TEST_CASE("SystemClock reads wall time and never goes back") {
  SystemClock c;
  const TimeNs wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  const TimeNs a = c.now_ns();
  const TimeNs b = c.now_ns();
  CHECK(b >= a);
  CHECK(a >= wall);
  CHECK(a - wall < 60 * kSecond);  // the same clock, not another time line
}

TEST_CASE("auth rejects every packet of random bytes and never crashes") {
  Net net;
  auto eve = net.raw(9);
  auto bob = net.auth(2, test_key());
  std::mt19937_64 rng(7);
  constexpr int kPackets = 20000;
  std::size_t short_ones = 0;
  std::vector<ReceivedPacket> out;
  for (int i = 0; i < kPackets; ++i) {
    TeamPacket p;
    p.team = kTeam;
    p.sender = static_cast<std::uint16_t>(rng() % 8);
    if (p.sender == 2) p.sender = 1;  // not bob's own id: the bus would drop it
    p.payload.resize(rng() % (kMaxTeamPayload + 1));
    for (auto& b : p.payload) b = static_cast<std::uint8_t>(rng());
    if (p.payload.size() < kAuthTrailerBytes) ++short_ones;
    REQUIRE(eve->publish_packet(p) == TransportStatus::ok);
    if (i % 1000 == 999) bob->take(out);
  }
  bob->take(out);
  CHECK(out.empty());
  const AuthCounters c = bob->auth_counters();
  CHECK(c.received == kPackets);
  CHECK(c.rejected_too_short == short_ones);
  CHECK(c.rejected_bad_mac == kPackets - short_ones);
  CHECK(bob->sender_count() == 0);
}

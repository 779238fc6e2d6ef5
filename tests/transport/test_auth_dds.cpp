// AuthenticatedChannel over real DDS participants on loopback, in one process: with both vendors
// built, the signer is on Cyclone DDS and the verifier on Fast DDS (the team key works across
// vendors, unlike DDS Security); otherwise both on the one vendor built. A raw channel on the
// signer's participant captures the signed packets and sends them back replayed, forged and as
// garbage: every one is rejected by cause.
#include <catch2/catch.hpp>

#include "dds_test_util.hpp"
#include "payload_pattern.hpp"
#include "tacit/transport/authenticated_channel.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;
using namespace std::chrono_literals;
using tacit::test::channel_config;
using tacit::test::dds_config;

namespace {

constexpr std::uint32_t kDomain = 226;
constexpr std::uint16_t kTeam = 6;

TeamKey key() {
  TeamKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i)
    k.bytes[i] = static_cast<std::uint8_t>(i * 11 + 3);
  return k;
}

std::unique_ptr<AuthenticatedChannel> wrap(std::unique_ptr<Channel> inner, std::uint16_t sender,
                                           const Clock& wall) {
  AuthChannelOptions o;
  o.team = kTeam;
  o.sender = sender;
  return std::make_unique<AuthenticatedChannel>(std::move(inner), key(), wall, o);
}

void check_auth_over_dds(const std::string& signer_backend, const std::string& verifier_backend) {
  INFO("signer " << signer_backend << ", verifier " << verifier_backend);
  SteadyClock steady;
  SystemClock wall;
  auto ts = make_transport(dds_config(signer_backend, kDomain), {&steady, nullptr});
  std::unique_ptr<Transport> tv_own;
  Transport* tv = ts.get();
  if (verifier_backend != signer_backend) {
    tv_own = make_transport(dds_config(verifier_backend, kDomain), {&steady, nullptr});
    tv = tv_own.get();
  }
  auto alice = wrap(ts->open_channel(channel_config(kTeam, 1, true)), 1, wall);
  auto eve = ts->open_channel(channel_config(kTeam, 9, true));
  auto bob = wrap(tv->open_channel(channel_config(kTeam, 2, true)), 2, wall);
  CHECK(bob->backend_name() == "auth(" + verifier_backend + ")");
  REQUIRE(tacit::test::eventually([&] {
    return alice->matched_peers() >= 2 && eve->matched_peers() >= 2 && bob->matched_peers() >= 2;
  }));

  constexpr std::uint32_t kPackets = 20;
  for (std::uint32_t i = 0; i < kPackets; ++i)
    REQUIRE(alice->publish(tacit::test::pattern_payload(1, i, kMaxAuthenticatedPayload)) ==
            TransportStatus::ok);
  std::vector<ReceivedPacket> got, captured;
  REQUIRE(tacit::test::collect(*bob, got, kPackets) == kPackets);
  REQUIRE(tacit::test::collect(*eve, captured, kPackets) == kPackets);
  for (std::uint32_t i = 0; i < kPackets; ++i) {
    CHECK(got[i].packet.sender == 1);
    CHECK(got[i].packet.payload == tacit::test::pattern_payload(1, i, kMaxAuthenticatedPayload));
    // the trailer is on the wire
    CHECK(captured[i].packet.payload.size() ==
          tacit::test::pattern_size(i, kMaxAuthenticatedPayload) + kAuthTrailerBytes);
  }

  // Eve sends back 5 captures as they are, 5 with one bit flipped, 5 of random-looking bytes.
  for (std::uint32_t i = 0; i < 5; ++i) {
    REQUIRE(eve->publish_packet(captured[i].packet) == TransportStatus::ok);
    TeamPacket forged = captured[i + 5].packet;
    forged.payload[forged.payload.size() - 1 - i] ^= 0x10;
    REQUIRE(eve->publish_packet(forged) == TransportStatus::ok);
    TeamPacket garbage = captured[i + 10].packet;
    for (std::size_t b = 0; b < garbage.payload.size(); ++b)
      garbage.payload[b] = static_cast<std::uint8_t>(b * 31 + i);
    REQUIRE(eve->publish_packet(garbage) == TransportStatus::ok);
  }
  // Rejections are counted when the packets are taken (take() and wait() check them).
  std::vector<ReceivedPacket> more;
  REQUIRE(tacit::test::eventually([&] {
    bob->take(more);
    return bob->auth_counters().received == kPackets + 15;
  }));
  CHECK(more.empty());
  const AuthCounters c = bob->auth_counters();
  CHECK(c.accepted == kPackets);
  CHECK(c.rejected_duplicate == 5);
  CHECK(c.rejected_bad_mac == 10);
  CHECK(alice->auth_counters().sent == kPackets);
}

}  // namespace

#if TACIT_TEST_CYCLONEDDS && TACIT_TEST_FASTDDS
TEST_CASE("auth over DDS signed on cyclonedds verified on fastdds") {
  check_auth_over_dds("cyclonedds", "fastdds");
}
#elif TACIT_TEST_CYCLONEDDS
TEST_CASE("auth over DDS on cyclonedds") {
  check_auth_over_dds("cyclonedds", "cyclonedds");
}
#elif TACIT_TEST_FASTDDS
TEST_CASE("auth over DDS on fastdds") {
  check_auth_over_dds("fastdds", "fastdds");
}
#endif

#include <catch2/catch.hpp>

#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;

namespace {
std::unique_ptr<Channel> open(Transport& t, std::uint16_t sender, std::string topic = "team") {
  ChannelConfig c;
  c.topic = std::move(topic);
  c.team = 5;
  c.sender = sender;
  return t.open_channel(c);
}
TransportConfig config_for(std::string backend) {
  TransportConfig c;
  c.backend = std::move(backend);
  return c;
}
}  // namespace

TEST_CASE("inproc delivers to every other channel on the topic / stamped by the clock") {
  ManualClock clock(1000);
  InprocBus bus;
  TransportConfig cfg;
  cfg.backend = "inproc";
  auto t = make_transport(cfg, {&clock, &bus});
  auto a = open(*t, 1), b = open(*t, 2), c = open(*t, 3), other = open(*t, 4, "elsewhere");
  REQUIRE(a->matched_peers() == 2);

  const std::vector<std::uint8_t> payload{1, 2, 3};
  clock.advance(500);
  REQUIRE(a->publish(payload) == TransportStatus::ok);
  REQUIRE(a->publish(payload) == TransportStatus::ok);

  std::vector<ReceivedPacket> got;
  REQUIRE(b->take(got) == 2);
  REQUIRE(c->take(got) == 2);
  REQUIRE(a->take(got) == 0);
  REQUIRE(other->take(got) == 0);
  CHECK(got[0].packet.sender == 1);
  CHECK(got[0].packet.team == 5);
  CHECK(got[0].packet.sequence == 0);
  CHECK(got[1].packet.sequence == 1);
  CHECK(got[0].packet.send_stamp_ns == 1500);
  CHECK(got[0].receive_stamp_ns == 1500);
  CHECK(got[0].packet.payload == payload);
  CHECK(a->counters().published == 2);
  CHECK(b->counters().received == 2);
}

TEST_CASE("inproc refuses oversized payloads and publishing after close") {
  ManualClock clock;
  InprocBus bus;
  auto t = make_transport(config_for("inproc"), {&clock, &bus});
  auto a = open(*t, 1), b = open(*t, 2);
  std::vector<std::uint8_t> big(kMaxTeamPayload + 1, 0);
  CHECK(a->publish(big) == TransportStatus::payload_too_large);
  a->close();
  CHECK(a->publish(std::vector<std::uint8_t>{1}) == TransportStatus::closed);
  CHECK(a->counters().publish_failed == 2);
  std::vector<ReceivedPacket> got;
  CHECK(b->take(got) == 0);
  CHECK(b->matched_peers() == 0);
}

TEST_CASE("inproc inbox overflow is counted / not silent") {
  ManualClock clock;
  InprocBus bus;
  auto t = make_transport(config_for("inproc"), {&clock, &bus});
  ChannelConfig small;
  small.sender = 2;
  small.qos.inbox_capacity = 3;
  auto a = open(*t, 1, "tacit_team");
  auto b = t->open_channel(small);
  for (int i = 0; i < 5; ++i)
    REQUIRE(a->publish(std::vector<std::uint8_t>{1}) == TransportStatus::ok);
  CHECK(b->counters().received == 3);
  CHECK(b->counters().inbox_overflow == 2);
}

TEST_CASE("unknown transport names are a clear error listing the known ones") {
  ManualClock clock;
  try {
    make_transport(config_for("zenoh"), {&clock, nullptr});
    FAIL("no exception");
  } catch (const TransportError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("unknown transport 'zenoh'") != std::string::npos);
    CHECK(msg.find("cyclonedds, fastdds, inproc") != std::string::npos);
  }
}

TEST_CASE("inproc delivers another channel's packets with our own team+sender / never our own") {
  // Own writes are told by the channel that wrote them, not by the ids: b has a's team and
  // sender (a forger, or a second robot with our number) and is heard; the packet path rejects
  // such packets as unexpected_sender.
  ManualClock clock(100);
  InprocBus bus;
  auto t = make_transport(config_for("inproc"), {&clock, &bus});
  auto a = open(*t, 2), b = open(*t, 2);
  REQUIRE(a->matched_peers() == 1);
  REQUIRE(a->publish(std::vector<std::uint8_t>{0xA0}) == TransportStatus::ok);
  REQUIRE(a->publish(std::vector<std::uint8_t>{0xA1}) == TransportStatus::ok);
  REQUIRE(b->publish(std::vector<std::uint8_t>{0xB0}) == TransportStatus::ok);
  std::vector<ReceivedPacket> at_a, at_b;
  REQUIRE(a->take(at_a) == 1);
  CHECK(at_a[0].packet.team == 5);
  CHECK(at_a[0].packet.sender == 2);
  CHECK(at_a[0].packet.payload == std::vector<std::uint8_t>{0xB0});
  REQUIRE(b->take(at_b) == 2);
  CHECK(at_b[0].packet.sender == 2);
  CHECK(at_b[0].packet.payload == std::vector<std::uint8_t>{0xA0});
  CHECK(at_b[1].packet.payload == std::vector<std::uint8_t>{0xA1});
  // The bus never hands a channel its own writes, so there is nothing to ignore.
  CHECK(a->counters().received == 1);
  CHECK(a->counters().own_samples_ignored == 0);
  CHECK(b->counters().received == 2);
  CHECK(b->counters().own_samples_ignored == 0);
}

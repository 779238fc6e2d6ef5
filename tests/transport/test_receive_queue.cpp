// The receive queue both DDS backends file their samples into: the IDL's 128-byte bound is
// enforced there (Fast DDS 2.9's generated deserializer accepts longer payloads), samples of the
// channel's own writer are ignored (told by the writer, not by the ids), a full inbox counts
// overflow.
#include <catch2/catch.hpp>

#include "../../transport/src/backends.hpp"
#include "tacit/transport/clock.hpp"

using namespace tacit;

TEST_CASE("the receive queue drops and counts payloads over 128 bytes") {
  ManualClock clock;
  detail::ReceiveQueue q(clock, 2);
  auto packet = [](std::uint16_t sender, std::size_t bytes) {
    TeamPacket p;
    p.team = 1;
    p.sender = sender;
    p.payload.assign(bytes, 0x5a);
    return p;
  };
  q.push(packet(2, 128), false);
  q.push(packet(2, 129), false);
  q.push(packet(2, 60000), false);
  q.push(packet(1, 10), true);  // our own writer's
  q.push(packet(3, 1), false);
  q.push(packet(3, 1), false);  // inbox of 2 is full
  ChannelCounters c;
  q.fill_counters(c);
  CHECK(c.oversize_dropped == 2);
  CHECK(c.own_samples_ignored == 1);
  CHECK(c.received == 2);
  CHECK(c.inbox_overflow == 1);
  std::vector<ReceivedPacket> out;
  REQUIRE(q.take(out, 10) == 2);
  CHECK(out[0].packet.payload.size() == 128);
  CHECK(out[1].packet.payload.size() == 1);
}

TEST_CASE("the receive queue tells own echoes by the writer, not by team+sender") {
  ManualClock clock(7);
  // A channel of team 1, sender 2 (the queue does not need to know: the ids do not decide).
  detail::ReceiveQueue q(clock, 8);
  auto packet = [](std::uint16_t team, std::uint16_t sender, std::uint32_t sequence) {
    TeamPacket p;
    p.team = team;
    p.sender = sender;
    p.sequence = sequence;
    p.payload = {1, 2};
    return p;
  };
  q.push(packet(1, 2, 0), true);    // our own write, handed back by the vendor
  q.push(packet(1, 2, 10), false);  // another writer claiming our team+sender
  q.push(packet(1, 3, 11), true);   // our own writer, whatever ids it wrote (publish_packet)
  q.push(packet(1, 2, 12), false);
  ChannelCounters c;
  q.fill_counters(c);
  CHECK(c.own_samples_ignored == 2);
  CHECK(c.received == 2);
  CHECK(c.bytes_received == 4);
  std::vector<ReceivedPacket> out;
  REQUIRE(q.take(out, 10) == 2);
  CHECK(out[0].packet.sender == 2);
  CHECK(out[0].packet.sequence == 10);
  CHECK(out[0].receive_stamp_ns == 7);
  CHECK(out[1].packet.sequence == 12);
  q.close();
  q.push(packet(1, 2, 13), true);  // after close(): ignored, not counted
  q.push(packet(1, 2, 14), false);
  q.fill_counters(c);
  CHECK(c.own_samples_ignored == 2);
  CHECK(c.received == 2);
}

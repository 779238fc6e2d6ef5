// The receive queue both DDS backends file their samples into: the IDL's 128-byte bound is
// enforced there (Fast DDS 2.9's generated deserializer accepts longer payloads), own samples
// are ignored, a full inbox counts overflow.
#include <catch2/catch.hpp>

#include "../../transport/src/backends.hpp"
#include "tacit/transport/clock.hpp"

using namespace tacit;

TEST_CASE("the receive queue drops and counts payloads over 128 bytes") {
  ManualClock clock;
  detail::ReceiveQueue q(clock, 1, 1, 2);
  auto packet = [](std::uint16_t sender, std::size_t bytes) {
    TeamPacket p;
    p.team = 1;
    p.sender = sender;
    p.payload.assign(bytes, 0x5a);
    return p;
  };
  q.push(packet(2, 128));
  q.push(packet(2, 129));
  q.push(packet(2, 60000));
  q.push(packet(1, 10));  // our own
  q.push(packet(3, 1));
  q.push(packet(3, 1));  // inbox of 2 is full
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

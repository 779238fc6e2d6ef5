// The daemon's stack: AuthenticatedChannel → ShapedChannel (netem) → inproc. What the shaper
// corrupts fails the tag; what it duplicates is rejected as a duplicate; the budget counts the
// signed packets.
#include <catch2/catch.hpp>

#include "tacit/netem/shaper.hpp"
#include "tacit/transport/authenticated_channel.hpp"
#include "tacit/transport/inproc.hpp"

using namespace tacit;

namespace {

constexpr std::uint16_t kTeam = 3;

TeamKey key() {
  TeamKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i)
    k.bytes[i] = static_cast<std::uint8_t>(7 * i + 1);
  return k;
}

struct Stack {
  ManualClock clock{5'000'000'000};
  InprocBus bus;
  std::unique_ptr<Transport> transport = make_inproc_transport({}, {&clock, &bus});
  ShapedChannel* shaper_of_last = nullptr;

  std::unique_ptr<AuthenticatedChannel> robot(std::uint16_t sender, const ShaperProfile& profile,
                                              std::uint64_t seed = 1) {
    ChannelConfig c;
    c.team = kTeam;
    c.sender = sender;
    auto shaped = open_shaped_channel(*transport, c, profile, clock, seed);
    shaper_of_last = shaped.get();
    AuthChannelOptions o;
    o.team = kTeam;
    o.sender = sender;
    return std::make_unique<AuthenticatedChannel>(std::move(shaped), key(), clock, o);
  }
};

}  // namespace

TEST_CASE("auth over the shaper rejects every corrupted copy as bad_mac") {
  Stack s;
  ShaperProfile clean;
  ShaperProfile corrupting;
  corrupting.impairments.corrupt_probability = 1.0;
  auto alice = s.robot(1, clean);
  auto bob = s.robot(2, corrupting);
  ShapedChannel* bob_shaper = s.shaper_of_last;
  auto carol = s.robot(3, clean);
  constexpr int kPackets = 200;
  for (int i = 0; i < kPackets; ++i) {
    REQUIRE(alice->publish(std::vector<std::uint8_t>(60, static_cast<std::uint8_t>(i))) ==
            TransportStatus::ok);
  }
  std::vector<ReceivedPacket> out;
  CHECK(bob->take(out) == 0);
  CHECK(bob_shaper->shaper_counters().corrupted == kPackets);
  CHECK(bob->auth_counters().rejected_bad_mac == kPackets);
  CHECK(carol->take(out) == kPackets);  // the clean receiver gets them all
  CHECK(alice->backend_name() == "auth(netem(inproc))");
}

TEST_CASE("auth over the shaper rejects every duplicated copy and the budget counts packets") {
  Stack s;
  ShaperProfile duplicating;
  duplicating.impairments.duplicate_probability = 1.0;
  duplicating.budget.packets = 50;
  ShaperProfile clean;
  auto alice = s.robot(1, clean);
  auto bob = s.robot(2, duplicating);
  ShapedChannel* bob_shaper = s.shaper_of_last;
  for (int i = 0; i < 30; ++i)
    REQUIRE(alice->publish(std::vector<std::uint8_t>(112, 1)) == TransportStatus::ok);
  std::vector<ReceivedPacket> out;
  CHECK(bob->take(out) == 30);
  CHECK(bob_shaper->shaper_counters().duplicated == 30);
  CHECK(bob->auth_counters().rejected_duplicate == 30);
  CHECK(bob->auth_counters().accepted == 30);
  for (const auto& r : out) CHECK(r.packet.payload.size() == 112);

  // The signed packet is 128 bytes: within the SPL size limit, one budget unit each.
  ShapedChannel* dave_shaper = nullptr;
  {
    auto dave = s.robot(4, duplicating);  // budget 50
    dave_shaper = s.shaper_of_last;
    for (int i = 0; i < 50; ++i)
      REQUIRE(dave->publish(std::vector<std::uint8_t>(112, 2)) == TransportStatus::ok);
    CHECK(dave->publish(std::vector<std::uint8_t>(112, 2)) == TransportStatus::over_budget);
    CHECK(dave->auth_counters().inner_failed == 1);
    CHECK(dave_shaper->shaper_counters().sent == 50);
    CHECK(dave_shaper->shaper_counters().refused_too_large == 0);
  }
}

namespace {

/// An inner channel whose vendor dropped `n` samples that did not deserialize (what a DDS
/// backend counts; the inproc backend never has any). Everything else is the wrapped channel's.
class UndeserializableChannel final : public Channel {
 public:
  UndeserializableChannel(std::unique_ptr<Channel> inner, std::uint64_t n)
      : inner_(std::move(inner)), n_(n) {}
  TransportStatus publish(std::span<const std::uint8_t> payload) override {
    return inner_->publish(payload);
  }
  TransportStatus publish_packet(const TeamPacket& packet) override {
    return inner_->publish_packet(packet);
  }
  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max) override {
    return inner_->take(out, max);
  }
  bool wait(std::chrono::nanoseconds timeout) override { return inner_->wait(timeout); }
  int matched_peers() const override { return inner_->matched_peers(); }
  void close() override { inner_->close(); }
  ChannelCounters counters() const override {
    ChannelCounters c = inner_->counters();
    c.deserialize_failed = n_;
    return c;
  }
  std::string backend_name() const override { return inner_->backend_name(); }

 private:
  std::unique_ptr<Channel> inner_;
  std::uint64_t n_;
};

}  // namespace

TEST_CASE("the vendor's deserialize_failed passes through the shaper and the authentication") {
  Stack s;
  ChannelConfig c;
  c.team = kTeam;
  c.sender = 1;
  auto inner = std::make_unique<UndeserializableChannel>(s.transport->open_channel(c), 7);
  ShapedChannelOptions so;
  so.team = kTeam;
  so.sender = 1;
  auto shaped = std::make_unique<ShapedChannel>(std::move(inner), ShaperProfile{}, s.clock, 1, so);
  CHECK(shaped->counters().deserialize_failed == 7);
  AuthChannelOptions ao;
  ao.team = kTeam;
  ao.sender = 1;
  AuthenticatedChannel auth(std::move(shaped), key(), s.clock, ao);
  CHECK(auth.counters().deserialize_failed == 7);
  // The inproc backend has nothing to deserialize.
  CHECK(s.transport->open_channel(c)->counters().deserialize_failed == 0);
}

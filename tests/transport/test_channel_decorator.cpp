// ChannelDecorator: what AuthenticatedChannel and ShapedChannel share (the owned inner channel,
// matched_peers, the "<layer>(<inner>)" name, the counters only the layers below can know).
#include <catch2/catch.hpp>

#include "tacit/transport/channel_decorator.hpp"
#include "tacit/transport/status.hpp"

using namespace tacit;

namespace {

/// An inner channel with fixed counters and peers.
class FixedChannel final : public Channel {
 public:
  TransportStatus publish(std::span<const std::uint8_t>) override { return TransportStatus::ok; }
  TransportStatus publish_packet(const TeamPacket&) override { return TransportStatus::ok; }
  std::size_t take(std::vector<ReceivedPacket>&, std::size_t) override { return 0; }
  bool wait(std::chrono::nanoseconds) override { return false; }
  int matched_peers() const override { return 4; }
  void close() override {}
  ChannelCounters counters() const override {
    ChannelCounters c;
    c.published = 100;
    c.received = 200;
    c.own_samples_ignored = 3;
    c.inbox_overflow = 5;
    c.oversize_dropped = 7;
    c.deserialize_failed = 11;
    return c;
  }
  std::string backend_name() const override { return "fixed"; }
};

/// The smallest decorator: forwards nothing but what the base gives, counts its own publishes.
class CountingLayer final : public ChannelDecorator {
 public:
  explicit CountingLayer(std::unique_ptr<Channel> inner)
      : ChannelDecorator(std::move(inner), "count") {}
  TransportStatus publish(std::span<const std::uint8_t>) override {
    ++published_;
    return TransportStatus::ok;
  }
  TransportStatus publish_packet(const TeamPacket&) override { return TransportStatus::ok; }
  std::size_t take(std::vector<ReceivedPacket>&, std::size_t) override { return 0; }
  bool wait(std::chrono::nanoseconds) override { return false; }
  void close() override {}
  ChannelCounters counters() const override {
    ChannelCounters app;
    app.published = published_;
    return with_inner_counters(app);
  }

 private:
  std::uint64_t published_ = 0;
};

}  // namespace

TEST_CASE("a channel decorator names its layer, forwards peers and the counters from below") {
  auto inner = std::make_unique<FixedChannel>();
  Channel* below = inner.get();
  auto outer = std::make_unique<CountingLayer>(std::move(inner));
  CHECK(&outer->inner() == below);
  CHECK(outer->backend_name() == "count(fixed)");
  CHECK(outer->matched_peers() == 4);
  const std::vector<std::uint8_t> payload{1};
  REQUIRE(outer->publish(payload) == TransportStatus::ok);
  const ChannelCounters c = outer->counters();
  CHECK(c.published == 1);  // this layer's view
  CHECK(c.received == 0);
  CHECK(c.own_samples_ignored == 3);  // only the layers below know these
  CHECK(c.inbox_overflow == 5);
  CHECK(c.oversize_dropped == 7);
  CHECK(c.deserialize_failed == 11);
  // Stacked: the name nests, the counters from below pass through every layer.
  CountingLayer top(std::move(outer));
  CHECK(top.backend_name() == "count(count(fixed))");
  CHECK(top.counters().oversize_dropped == 7);
  CHECK(top.counters().published == 0);
}

TEST_CASE("a channel decorator refuses a null inner channel") {
  CHECK_THROWS_AS(CountingLayer(nullptr), TransportError);
}

#include "tacit/transport/inproc.hpp"

#include <algorithm>
#include <deque>

#include "inproc_local.hpp"

namespace tacit {

class InprocChannel final : public Channel {
 public:
  InprocChannel(InprocBus& bus, const Clock& clock, ChannelConfig config)
      : bus_(bus), clock_(clock), config_(std::move(config)) {
    bus_.attach(this);
  }
  ~InprocChannel() override { close(); }

  const std::string& topic() const { return config_.topic; }

  TransportStatus publish(std::span<const std::uint8_t> payload) override {
    const TransportStatus status = publish_packet(
        make_team_packet(config_.team, config_.sender, next_sequence_, clock_.now_ns(), payload));
    if (status == TransportStatus::ok) ++next_sequence_;
    return status;
  }

  TransportStatus publish_packet(const TeamPacket& packet) override {
    std::lock_guard lock(mutex_);
    TransportStatus status = TransportStatus::ok;
    if (closed_) {
      status = TransportStatus::closed;
    } else if (packet.payload.size() > kMaxTeamPayload) {
      status = TransportStatus::payload_too_large;
    }
    if (status != TransportStatus::ok) {
      ++counters_.publish_failed;
      return status;
    }
    ++counters_.published;
    counters_.bytes_published += packet.payload.size();
    // Deliver outside our own lock: receivers lock their own mutex.
    mutex_.unlock();
    bus_.deliver(this, packet);
    mutex_.lock();
    return TransportStatus::ok;
  }

  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max) override {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    while (n < max && !inbox_.empty()) {
      out.push_back(std::move(inbox_.front()));
      inbox_.pop_front();
      ++n;
    }
    return n;
  }

  bool wait(std::chrono::nanoseconds) override {
    std::lock_guard lock(mutex_);
    return !inbox_.empty();
  }

  int matched_peers() const override {
    return static_cast<int>(bus_.channel_count(config_.topic)) - (closed_ ? 0 : 1);
  }

  void close() override {
    {
      std::lock_guard lock(mutex_);
      if (closed_) return;
      closed_ = true;
    }
    bus_.detach(this);
  }

  ChannelCounters counters() const override {
    std::lock_guard lock(mutex_);
    return counters_;
  }

  std::string backend_name() const override { return "inproc"; }

  /// Called by the bus with the bus lock held, for a packet of another channel (the bus never
  /// hands a channel its own writes, so own_samples_ignored stays 0). Delivered whatever ids it
  /// carries, even our own team+sender: rejecting those is the packet path's job.
  void receive(const TeamPacket& packet) {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    if (inbox_.size() >= config_.qos.inbox_capacity) {
      ++counters_.inbox_overflow;
      return;
    }
    ++counters_.received;
    counters_.bytes_received += packet.payload.size();
    inbox_.push_back(ReceivedPacket{packet, clock_.now_ns()});
  }

 private:
  InprocBus& bus_;
  const Clock& clock_;
  ChannelConfig config_;
  mutable std::mutex mutex_;
  bool closed_ = false;
  std::uint32_t next_sequence_ = 0;
  std::deque<ReceivedPacket> inbox_;
  ChannelCounters counters_;
};

std::size_t InprocBus::channel_count(const std::string& topic) const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(
      std::count_if(channels_.begin(), channels_.end(),
                    [&](const InprocChannel* c) { return c->topic() == topic; }));
}

void InprocBus::attach(InprocChannel* channel) {
  std::lock_guard lock(mutex_);
  channels_.push_back(channel);
}

void InprocBus::detach(InprocChannel* channel) {
  std::lock_guard lock(mutex_);
  channels_.erase(std::remove(channels_.begin(), channels_.end(), channel), channels_.end());
}

std::size_t InprocBus::deliver(const InprocChannel* from, const TeamPacket& packet) {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (InprocChannel* c : channels_) {
    if (c == from || c->topic() != from->topic()) continue;
    c->receive(packet);
    ++n;
  }
  return n;
}

namespace {

class InprocTransport final : public Transport {
 public:
  InprocTransport(InprocBus& bus, const Clock& clock) : bus_(bus), clock_(clock) {}
  std::unique_ptr<Channel> open_channel(const ChannelConfig& config) override {
    return std::make_unique<InprocChannel>(bus_, clock_, config);
  }
  std::unique_ptr<LocalChannel> open_local(const LocalChannelConfig& config) override {
    return detail::make_inproc_local_channel(bus_, config);
  }
  std::string backend_name() const override { return "inproc"; }

 private:
  InprocBus& bus_;
  const Clock& clock_;
};

}  // namespace

std::unique_ptr<Transport> make_inproc_transport(const TransportConfig&,
                                                 const TransportContext& context) {
  if (context.inproc_bus == nullptr)
    throw TransportError("inproc transport: no InprocBus given (TransportContext::inproc_bus)");
  if (context.clock == nullptr)
    throw TransportError("inproc transport: no clock given (TransportContext::clock)");
  return std::make_unique<InprocTransport>(*context.inproc_bus, *context.clock);
}

}  // namespace tacit

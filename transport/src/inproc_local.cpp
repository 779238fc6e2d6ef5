#include "inproc_local.hpp"

#include <algorithm>

#include "local_base.hpp"

namespace tacit {

/// A local channel on an InprocBus. write() delivers synchronously through the bus (bus lock,
/// then each receiver's inbox lock); close() detaches from the bus.
class InprocLocalChannel final : public detail::LocalChannelBase {
 public:
  InprocLocalChannel(InprocBus& bus, const LocalChannelConfig& config)
      : LocalChannelBase(config), bus_(bus) {
    bus_.attach_local(this);
  }
  ~InprocLocalChannel() override { close(); }

  /// Never blocks: a manual clock drives the inproc backend.
  bool wait(std::chrono::nanoseconds) override {
    return LocalChannelBase::wait(std::chrono::nanoseconds(0));
  }

  std::string backend_name() const override { return "inproc"; }

  /// Called by the bus with the bus lock held.
  template <class T>
  void receive(const T& s) {
    T copy = s;
    inbox().push(std::move(copy));
  }
  bool subscribes(LocalTopic t) const { return (config().subscribe & t) != 0; }

 protected:
  TransportStatus write(const local::PerceptionInput& s) override { return deliver(s); }
  TransportStatus write(const local::RoleOutput& s) override { return deliver(s); }
  TransportStatus write(const local::RobotStatus& s) override { return deliver(s); }
  void shutdown() override { bus_.detach_local(this); }

 private:
  template <class T>
  TransportStatus deliver(const T& s) {
    bus_.deliver_local(this, s);
    return TransportStatus::ok;
  }

  InprocBus& bus_;
};

namespace {

template <class T>
std::size_t deliver_to(const std::vector<InprocLocalChannel*>& channels,
                       const InprocLocalChannel* from, LocalTopic topic, const T& s) {
  std::size_t n = 0;
  for (InprocLocalChannel* c : channels) {
    if (c == from || !c->subscribes(topic)) continue;
    c->receive(s);
    ++n;
  }
  return n;
}

}  // namespace

std::size_t InprocBus::local_channel_count() const {
  std::lock_guard lock(local_mutex_);
  return local_channels_.size();
}

void InprocBus::attach_local(InprocLocalChannel* channel) {
  std::lock_guard lock(local_mutex_);
  local_channels_.push_back(channel);
}

void InprocBus::detach_local(InprocLocalChannel* channel) {
  std::lock_guard lock(local_mutex_);
  local_channels_.erase(std::remove(local_channels_.begin(), local_channels_.end(), channel),
                        local_channels_.end());
}

std::size_t InprocBus::deliver_local(const InprocLocalChannel* from,
                                     const local::PerceptionInput& s) {
  std::lock_guard lock(local_mutex_);
  return deliver_to(local_channels_, from, kLocalPerception, s);
}

std::size_t InprocBus::deliver_local(const InprocLocalChannel* from, const local::RoleOutput& s) {
  std::lock_guard lock(local_mutex_);
  return deliver_to(local_channels_, from, kLocalRole, s);
}

std::size_t InprocBus::deliver_local(const InprocLocalChannel* from, const local::RobotStatus& s) {
  std::lock_guard lock(local_mutex_);
  return deliver_to(local_channels_, from, kLocalStatus, s);
}

namespace detail {

std::unique_ptr<LocalChannel> make_inproc_local_channel(InprocBus& bus,
                                                        const LocalChannelConfig& config) {
  validate_local_config(config, "inproc");
  return std::make_unique<InprocLocalChannel>(bus, config);
}

}  // namespace detail
}  // namespace tacit

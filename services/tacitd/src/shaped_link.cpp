#include "tacit/daemon/shaped_link.hpp"

#include "tacit/netem/shaper.hpp"

namespace tacit {

struct ShapedLink::Impl {
  std::unique_ptr<Transport> transport;
  std::unique_ptr<ShapedChannel> channel;
};

ShapedLink::ShapedLink(const DaemonConfig& config, const TransportContext& context)
    : impl_(std::make_unique<Impl>()) {
  TransportConfig tc = to_transport_config(config);
  if (context.inproc_bus != nullptr) tc.backend = "inproc";
  impl_->transport = make_transport(tc, context);
  ChannelConfig cc;
  cc.topic = config.topic;
  cc.team = config.team;
  cc.sender = static_cast<std::uint16_t>(config.robot);
  const ShaperProfile defaults{};
  const ShaperProfile& profile = config.shaper_profile ? *config.shaper_profile : defaults;
  if (context.clock == nullptr) throw TransportError("ShapedLink: context.clock is required");
  impl_->channel =
      open_shaped_channel(*impl_->transport, cc, profile, *context.clock, config.effective_seed());
}

ShapedLink::~ShapedLink() {
  if (impl_) {
    impl_->channel.reset();
    impl_->transport.reset();
  }
}

Channel& ShapedLink::channel() {
  return *impl_->channel;
}
Transport& ShapedLink::transport() {
  return *impl_->transport;
}
std::uint64_t ShapedLink::used() const {
  return impl_->channel->budget_used();
}
std::uint64_t ShapedLink::remaining() const {
  return impl_->channel->budget_remaining();
}
void ShapedLink::set_profile(const ShaperProfile& profile) {
  impl_->channel->set_profile(profile);
}
std::vector<std::pair<std::string, std::uint64_t>> ShapedLink::shaper_counters() const {
  return counters_as_list(impl_->channel->shaper_counters());
}
void ShapedLink::close() {
  impl_->channel->close();
}

}  // namespace tacit

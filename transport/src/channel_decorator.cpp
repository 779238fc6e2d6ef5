#include "tacit/transport/channel_decorator.hpp"

#include "tacit/transport/status.hpp"

namespace tacit {

ChannelDecorator::ChannelDecorator(std::unique_ptr<Channel> inner, std::string layer)
    : inner_(std::move(inner)), layer_(std::move(layer)) {
  if (!inner_) throw TransportError(layer_ + " channel: no inner channel given");
}

std::string ChannelDecorator::backend_name() const {
  return layer_ + "(" + inner_->backend_name() + ")";
}

ChannelCounters ChannelDecorator::with_inner_counters(ChannelCounters app) const {
  const ChannelCounters in = inner_->counters();
  app.own_samples_ignored = in.own_samples_ignored;
  app.inbox_overflow = in.inbox_overflow;
  app.oversize_dropped = in.oversize_dropped;
  app.deserialize_failed = in.deserialize_failed;  // dropped by the vendor, before this layer
  return app;
}

}  // namespace tacit

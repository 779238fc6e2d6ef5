#pragma once
// The part every Channel decorator shares (AuthenticatedChannel, netem's ShapedChannel): it owns
// the decorated channel, forwards matched_peers(), names itself "<layer>(<inner>)", and fills
// in the counters only the layers below it can know. A decorator implements the rest of
// Channel (publish, publish_packet, take, wait, close, counters).
#include <memory>
#include <string>

#include "tacit/transport/channel.hpp"

namespace tacit {

class ChannelDecorator : public Channel {
 public:
  /// The inner channel's.
  int matched_peers() const override { return inner_->matched_peers(); }
  /// "<layer>(<inner's backend_name()>)", e.g. "auth(netem(cyclonedds))".
  std::string backend_name() const override;

  /// The decorated channel (e.g. to reach a ShapedChannel's controls under an
  /// AuthenticatedChannel through a pointer kept before handing it over).
  Channel& inner() { return *inner_; }
  const Channel& inner() const { return *inner_; }

 protected:
  /// Takes `inner`; `layer` names this decorator in backend_name() and in the error. Throws
  /// TransportError if `inner` is null.
  ChannelDecorator(std::unique_ptr<Channel> inner, std::string layer);

  /// `app` (this layer's view: published, publish_failed, received, bytes) with what was dropped
  /// below it and only the inner channel counts: own_samples_ignored, inbox_overflow,
  /// oversize_dropped, deserialize_failed.
  ChannelCounters with_inner_counters(ChannelCounters app) const;

 private:
  std::unique_ptr<Channel> inner_;
  std::string layer_;
};

}  // namespace tacit

#pragma once
// In-process backend: deterministic delivery between channels of one process, stamped by an
// injected clock. For unit tests and the lockstep simulator. A publish delivers synchronously to
// every other channel on the same topic of the same bus, in the order the channels were opened,
// whatever team+sender the packet carries (also the receiver's own, as over DDS); never to the
// publishing channel itself (so its own_samples_ignored stays 0).
// Local channels (Transport::open_local) live on the same bus: a publish is delivered
// synchronously to every other local channel of the bus that subscribes that topic, in opening
// order, never to the publishing channel itself; LocalChannel::wait() does not block (it returns
// whether a sample is waiting), so a manual clock drives everything.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tacit/transport/transport.hpp"

namespace tacit {

class InprocChannel;
class InprocLocalChannel;

/// The shared medium. Owned by the caller and passed in TransportContext::inproc_bus; it must
/// outlive every channel opened on it.
class InprocBus {
 public:
  InprocBus() = default;
  InprocBus(const InprocBus&) = delete;
  InprocBus& operator=(const InprocBus&) = delete;

  /// Channels currently open on `topic`.
  std::size_t channel_count(const std::string& topic) const;
  /// Local channels currently open (any topics).
  std::size_t local_channel_count() const;

 private:
  friend class InprocChannel;
  friend class InprocLocalChannel;
  void attach(InprocChannel* channel);
  void detach(InprocChannel* channel);
  /// Delivers to all other attached channels on the topic; returns how many got it.
  std::size_t deliver(const InprocChannel* from, const TeamPacket& packet);
  void attach_local(InprocLocalChannel* channel);
  void detach_local(InprocLocalChannel* channel);
  /// Delivers a copy to every other attached local channel subscribing the sample's topic;
  /// returns how many got one.
  std::size_t deliver_local(const InprocLocalChannel* from, const local::PerceptionInput& s);
  std::size_t deliver_local(const InprocLocalChannel* from, const local::RoleOutput& s);
  std::size_t deliver_local(const InprocLocalChannel* from, const local::RobotStatus& s);

  mutable std::mutex mutex_;
  std::vector<InprocChannel*> channels_;
  mutable std::mutex local_mutex_;
  std::vector<InprocLocalChannel*> local_channels_;
};

/// Creates the inproc transport; context.inproc_bus and context.clock must be set (otherwise
/// TransportError).
std::unique_ptr<Transport> make_inproc_transport(const TransportConfig& config,
                                                 const TransportContext& context);

}  // namespace tacit

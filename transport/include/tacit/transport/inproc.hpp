#pragma once
// In-process backend: deterministic delivery between channels of one process, stamped by an
// injected clock. For unit tests and the lockstep simulator. A publish delivers synchronously to
// every other channel on the same topic of the same bus, in the order the channels were opened.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tacit/transport/transport.hpp"

namespace tacit {

class InprocChannel;

/// The shared medium. Owned by the caller and passed in TransportContext::inproc_bus; it must
/// outlive every channel opened on it.
class InprocBus {
 public:
  InprocBus() = default;
  InprocBus(const InprocBus&) = delete;
  InprocBus& operator=(const InprocBus&) = delete;

  /// Channels currently open on `topic`.
  std::size_t channel_count(const std::string& topic) const;

 private:
  friend class InprocChannel;
  void attach(InprocChannel* channel);
  void detach(InprocChannel* channel);
  /// Delivers to all other attached channels on the topic; returns how many got it.
  std::size_t deliver(const InprocChannel* from, const TeamPacket& packet);

  mutable std::mutex mutex_;
  std::vector<InprocChannel*> channels_;
};

/// Creates the inproc transport; context.inproc_bus and context.clock must be set (otherwise
/// TransportError).
std::unique_ptr<Transport> make_inproc_transport(const TransportConfig& config,
                                                 const TransportContext& context);

}  // namespace tacit

#pragma once
// Creating a transport (one DDS participant per process) and opening channels on it.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tacit/transport/channel.hpp"
#include "tacit/transport/clock.hpp"
#include "tacit/transport/local_channel.hpp"

namespace tacit {

class InprocBus;

/// Which backend and how it reaches the network. Defaults are safe for a laptop or a container:
/// loopback only, discovery kept on the host, no shared memory.
struct TransportConfig {
  std::string backend = "cyclonedds";  ///< one of known_transport_backends()
  std::uint32_t domain_id = 0;
  std::string interface_address = "127.0.0.1";  ///< the one interface DDS may use
  bool allow_multicast = true;     ///< SPDP multicast on that interface (see docs/dds-interop.md)
  bool shared_memory = false;      ///< vendor shared-memory / data-sharing transports
  std::vector<std::string> peers;  ///< extra unicast discovery peers (addresses)
  std::string vendor_xml;  ///< optional vendor config file (Cyclone XML / Fast DDS XML profile);
                           ///< empty: settings above are applied in code
  // --- spl-udp only (the DDS settings above do not apply to it) ---
  /// Destination of the team messages (IPv4): the field network's broadcast address.
  std::string broadcast_address = "127.255.255.255";
  /// UDP port of the team messages; 0: 10000 + ChannelConfig::team (the SPL rule).
  std::uint16_t team_port = 0;
  /// The DDS backend the local topics (perception, role, status) are opened on.
  std::string local_backend = "cyclonedds";
};

/// Everything a backend may need from its host process, injected (no globals).
struct TransportContext {
  const Clock* clock = nullptr;     ///< required: stamps sends and receives
  InprocBus* inproc_bus = nullptr;  ///< required for the inproc backend only
};

class Transport {
 public:
  virtual ~Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// Opens a channel on `config.topic`. Throws TransportError if the vendor refuses.
  virtual std::unique_ptr<Channel> open_channel(const ChannelConfig& config) = 0;

  /// Opens the local (intra-robot, unshaped) topics named by config.publish / config.subscribe
  /// on this transport's participant (see local_channel.hpp, docs/topics.md). Any number of
  /// local channels may be open at once, also alongside team channels. Throws TransportError for
  /// a bad config (bits outside LocalTopic, history_depth outside 1..10000, inbox_capacity 0,
  /// perception_robot without subscribing perception) or a vendor failure. The default throws
  /// "local topics not supported by backend <name>".
  virtual std::unique_ptr<LocalChannel> open_local(const LocalChannelConfig& config);
  virtual std::string backend_name() const = 0;

 protected:
  Transport() = default;
};

/// Names accepted by make_transport(), in a stable order.
const std::vector<std::string>& known_transport_backends();

/// Creates the backend named by config.backend. Throws TransportError for an unknown name (the
/// message lists the known ones), a backend not built into this binary, or a vendor failure.
std::unique_ptr<Transport> make_transport(const TransportConfig& config,
                                          const TransportContext& context);

}  // namespace tacit

#pragma once
// The one narrow interface between tacit and a network (in the spirit of ROS 2's rmw.h).
// A Channel is one topic of team packets, opened by a Transport. Backends: cyclonedds, fastdds,
// inproc, spl-udp (spl_udp.hpp: the SPL's UDP broadcasts; only the payload is on the wire); the
// netem shaper is a Channel that decorates another Channel.
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tacit/transport/packet.hpp"
#include "tacit/transport/status.hpp"

namespace tacit {

/// Counters every channel keeps. Monotonic; read with Channel::counters().
struct ChannelCounters {
  std::uint64_t published = 0;       ///< samples handed to the backend successfully
  std::uint64_t publish_failed = 0;  ///< publish() calls that returned anything but ok
  std::uint64_t received = 0;        ///< samples of other writers taken from the backend
  /// Samples of this channel's own writer that the backend handed back to its reader (both DDS
  /// vendors deliver a participant's writes to its own readers); dropped. Told by the writer,
  /// not by the ids: a sample of any other writer that carries our team+sender is delivered
  /// (and counted in received), for the packet path to reject as unexpected_sender. inproc:
  /// always 0 (the bus never hands a channel its own writes).
  std::uint64_t own_samples_ignored = 0;
  std::uint64_t inbox_overflow = 0;   ///< received samples dropped because the inbox was full
  std::uint64_t bytes_published = 0;  ///< payload bytes
  std::uint64_t bytes_received = 0;
  std::uint64_t oversize_dropped = 0;  ///< received samples over kMaxTeamPayload: dropped
  /// Samples the vendor received for our reader but could not deserialize as a TeamPacket
  /// (malformed, or written with a wider type of the same name: payload over kMaxTeamPayload);
  /// dropped by the vendor, never delivered. DDS backends only (inproc: always 0); see
  /// docs/dds-interop.md, "Samples that do not deserialize".
  std::uint64_t deserialize_failed = 0;
};

/// Quality of service of a channel. Team traffic is best-effort keep-last: lost is lost, the
/// shaper and the radio decide, not DDS retransmission.
struct ChannelQos {
  bool reliable = false;
  std::uint32_t history_depth = 16;   ///< keep-last depth of writer and reader
  std::size_t inbox_capacity = 1024;  ///< samples buffered for take(); beyond: inbox_overflow
};

struct ChannelConfig {
  std::string topic = "tacit_team";
  std::uint16_t team = 0;    ///< stamped on every packet we publish
  std::uint16_t sender = 0;  ///< our robot id, stamped on every packet we publish
  ChannelQos qos;
};

class Channel {
 public:
  virtual ~Channel() = default;
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  /// Publishes one packet with `payload` (team, sender, sequence and send stamp are filled in).
  /// Preconditions: payload.size() <= kMaxTeamPayload unless a shaper in front truncates.
  /// Returns ok when handed to the network; payload_too_large when over the limit; closed after
  /// close(); backend_error when the vendor failed; over_budget / queue_full from the shaper.
  /// Never blocks for long, never throws. Not thread-safe against itself.
  virtual TransportStatus publish(std::span<const std::uint8_t> payload) = 0;

  /// Publishes a fully formed packet as is (flags and sequence kept). Used by decorators and by
  /// tools that replay traffic. Same statuses as publish().
  virtual TransportStatus publish_packet(const TeamPacket& packet) = 0;

  /// Moves up to `max` received packets (from other writers, in arrival order; their team+sender
  /// may equal ours) to the end of `out` and returns how many. Never blocks. Thread-safe with
  /// respect to the backend's threads.
  virtual std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max = SIZE_MAX) = 0;

  /// Blocks until at least one packet can be taken or `timeout` passes; returns whether one can.
  /// Backends driven by a manual clock (inproc) return immediately.
  virtual bool wait(std::chrono::nanoseconds timeout) = 0;

  /// Number of remote readers/writers currently matched on this topic, or -1 if unknown.
  virtual int matched_peers() const = 0;

  /// Stops sending and receiving; further publish() returns closed. Idempotent.
  virtual void close() = 0;

  virtual ChannelCounters counters() const = 0;

  /// Name of the backend ("cyclonedds", "fastdds", "inproc", "spl-udp", or "netem(<inner>)").
  virtual std::string backend_name() const = 0;

 protected:
  Channel() = default;
};

}  // namespace tacit

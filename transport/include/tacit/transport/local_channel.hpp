#pragma once
// The local, unshaped interface of one robot's daemon over DDS: perception in, role and status
// out (types in local_types.hpp, IDL in idl/tacit_local.idl, topics in docs/topics.md). Opened by
// Transport::open_local() on the same participant as the team channel; never goes through netem.
// QoS of all three topics: reliable, keep-last depth 8, volatile.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tacit/transport/local_types.hpp"
#include "tacit/transport/status.hpp"

namespace tacit {

/// Which of the three local topics an endpoint writes and reads.
enum LocalTopic : std::uint8_t {
  kLocalPerception = 1 << 0,
  kLocalRole = 1 << 1,
  kLocalStatus = 1 << 2,
};

inline constexpr const char* kLocalPerceptionTopic = "tacit_local_perception";
inline constexpr const char* kLocalRoleTopic = "tacit_local_role";
inline constexpr const char* kLocalStatusTopic = "tacit_local_status";

struct LocalChannelConfig {
  std::uint8_t publish = 0;    ///< LocalTopic bits this endpoint writes
  std::uint8_t subscribe = 0;  ///< LocalTopic bits this endpoint reads
  /// When set, only perception samples with this robot id are kept (the daemon's own); others
  /// are counted in LocalCounters::perception_other_robot and dropped.
  std::optional<std::uint16_t> perception_robot;
  std::uint32_t history_depth = 8;   ///< keep-last depth of writers and readers
  std::size_t inbox_capacity = 256;  ///< per topic, samples buffered for take()
};

struct LocalCounters {
  std::uint64_t published = 0;
  std::uint64_t publish_failed = 0;  ///< refused (too large, closed, not opened for it) or vendor
  std::uint64_t received = 0;
  std::uint64_t perception_other_robot = 0;
  std::uint64_t inbox_overflow = 0;
  /// Samples of a subscribed topic the vendor received but could not deserialize as its type
  /// (malformed, or written with a wider type of the same name, e.g. more than local::kMaxBalls
  /// balls); dropped by the vendor, never delivered. DDS backends only (inproc: always 0); see
  /// docs/dds-interop.md, "Samples that do not deserialize".
  std::uint64_t deserialize_failed = 0;
};

class LocalChannel {
 public:
  virtual ~LocalChannel() = default;
  LocalChannel(const LocalChannel&) = delete;
  LocalChannel& operator=(const LocalChannel&) = delete;

  /// Publishes one sample. Returns ok when handed to the vendor; payload_too_large when a
  /// sequence or string exceeds its bound (nothing is sent); closed after close();
  /// invalid_argument when the endpoint was not opened to publish that topic; backend_error when
  /// the vendor failed. Never throws, never blocks for long. Not thread-safe against itself.
  virtual TransportStatus publish(const local::PerceptionInput& sample) = 0;
  virtual TransportStatus publish(const local::RoleOutput& sample) = 0;
  virtual TransportStatus publish(const local::RobotStatus& sample) = 0;

  /// Moves received samples (arrival order, at most `max`) to the end of `out`; returns how many.
  /// Never blocks. A topic not subscribed yields 0. Thread-safe w.r.t. the vendor's threads.
  virtual std::size_t take(std::vector<local::PerceptionInput>& out,
                           std::size_t max = SIZE_MAX) = 0;
  virtual std::size_t take(std::vector<local::RoleOutput>& out, std::size_t max = SIZE_MAX) = 0;
  virtual std::size_t take(std::vector<local::RobotStatus>& out, std::size_t max = SIZE_MAX) = 0;

  /// Blocks until a sample of any subscribed topic can be taken or `timeout` passes.
  virtual bool wait(std::chrono::nanoseconds timeout) = 0;

  /// Stops publishing and receiving; idempotent.
  virtual void close() = 0;
  virtual LocalCounters counters() const = 0;
  virtual std::string backend_name() const = 0;

 protected:
  LocalChannel() = default;
};

}  // namespace tacit

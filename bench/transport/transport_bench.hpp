#pragma once
// `tacit-bench transport`: round trips of 128-byte samples between this process (ping) and a
// spawned peer process (pong, the hidden `tacit-bench transport-pong` mode) over a real
// transport on loopback; with --shaper also through the netem shaper in the same run, so that
// its own cost is a ratio against the unshaped path measured under the same machine noise.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "latency_stats.hpp"

namespace tacit::bench {

struct TransportBenchOptions {
  std::string transport = "cyclonedds";  ///< this process: cyclonedds | fastdds | inproc
  std::string peer_transport;            ///< the pong process; empty: same as transport
  std::string shaper;                    ///< shaper profile YAML; empty: unshaped only
  std::uint32_t samples = 2000;          ///< measured round trips per path
  std::uint32_t warmup = 200;            ///< unmeasured round trips per path first
  std::uint32_t blocks = 10;             ///< paths alternate in this many blocks
  std::uint32_t window = 32;             ///< samples in flight in the throughput phase
  std::size_t size = 128;                ///< payload bytes
  std::uint32_t domain = 99;             ///< DDS domain id
  std::uint64_t seed = 1;                ///< shaper seed
  std::uint32_t timeout_ms = 1000;       ///< a round trip slower than this counts as lost
};

/// Results of one path (unshaped or shaped).
struct PathResult {
  std::string name;     ///< "unshaped" | "shaped"
  std::string backend;  ///< Channel::backend_name() of the pinging channel
  std::uint32_t attempted = 0;
  std::uint32_t completed = 0;
  std::uint32_t lost = 0;        ///< sent, no reply within timeout_ms
  std::uint32_t refused = 0;     ///< publish_packet() returned something else than ok
  LatencySummary rtt;            ///< round-trip time, completed samples
  LatencySummary send_call;      ///< duration of the publish_packet() call
  double round_trips_per_s = 0;  ///< completed / time spent in this path's blocks
};

struct ThroughputResult {
  std::uint32_t window = 0;
  std::uint32_t completed = 0;
  std::uint32_t lost = 0;
  double seconds = 0;
  double round_trips_per_s = 0;
  double payload_mbit_per_s = 0;  ///< payload bits both ways per second / 1e6
};

struct TransportBenchReport {
  TransportBenchOptions options;
  std::string peer_transport;
  int peer_pid = 0;        ///< 0 for inproc (pong runs in this process)
  double matching_ms = 0;  ///< from opening the channel to the first reply
  PathResult unshaped;
  std::optional<PathResult> shaped;
  ThroughputResult throughput;
  /// shaped / unshaped medians (0 without shaper).
  double shaper_rtt_ratio = 0;
  double shaper_send_call_ratio = 0;
  double shaper_cost_ns_per_round_trip = 0;  ///< shaped − unshaped median round trip
};

/// Runs the benchmark. `self_exe` is this binary (spawned as the pong). Throws
/// std::runtime_error (TransportError, ShaperProfileError, ...) with a clear message on bad
/// options, a missing peer, or when --shaper is given but the shaper is not built in.
TransportBenchReport run_transport_bench(const TransportBenchOptions& options,
                                         const std::string& self_exe);

/// The pong: echoes every packet on `topics` (sender 2) until stdin closes. Prints
/// "PONG READY" when its channels are open. Returns the process exit status.
int run_transport_pong(const std::string& transport, std::uint32_t domain,
                       const std::vector<std::string>& topics);

std::string format_report(const TransportBenchReport& report);
nlohmann::json report_json(const TransportBenchReport& report);

}  // namespace tacit::bench

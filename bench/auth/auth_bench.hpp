#pragma once
// `tacit-bench auth`: what authenticating team packets costs per packet. Over the inproc
// transport (no network noise), in alternating blocks so every path sees the same machine
// noise, it times
//   - publish on a plain channel and on an AuthenticatedChannel (the difference: signing),
//   - take of those packets on a plain channel and on an AuthenticatedChannel (the difference:
//     verifying: tag, window), and
//   - take of forged packets (random bytes) on an AuthenticatedChannel (a flood's cost),
// per packet, and reports medians, the per-block paired differences and the ratios against the
// plain channel measured in the same run (docs/reliability.md, "Authenticated team packets").
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "latency_stats.hpp"

namespace tacit::bench {

struct AuthBenchOptions {
  std::size_t packets = 2000;  ///< packets per path per block (>= 1)
  std::size_t blocks = 30;     ///< measured blocks (>= 1); one more is run first, unmeasured
  std::size_t size = 112;      ///< application payload bytes (<= 112: 128 minus the trailer)
  std::uint64_t seed = 1;      ///< key and payload bytes
};

struct AuthBenchReport {
  AuthBenchOptions options;
  std::string load;  ///< /proc/loadavg at the end of the run
  std::size_t trailer_bytes = 0;
  std::size_t max_payload = 0;
  // ns per packet, one sample per block
  LatencySummary plain_publish, auth_publish, plain_take, auth_take, forged_take;
  // auth − plain of the same block, ns per packet
  LatencySummary sign_overhead, verify_overhead;
  std::uint64_t accepted = 0;          ///< by the authenticated receiver (all must be)
  std::uint64_t rejected_bad_mac = 0;  ///< forged packets rejected (all must be)
};

/// Runs the benchmark. Throws std::invalid_argument for packets or blocks 0 or size > 112, and
/// std::runtime_error when a packet is lost or a forged one accepted (a bug, not a figure).
AuthBenchReport run_auth_bench(const AuthBenchOptions& options);

nlohmann::ordered_json report_json(const AuthBenchReport& report);
std::string format_report(const AuthBenchReport& report);

}  // namespace tacit::bench

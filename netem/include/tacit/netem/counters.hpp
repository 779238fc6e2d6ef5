#pragma once
// Per-cause counters of one shaped channel. Monotonic; read with ShapedChannel::shaper_counters().
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tacit {

struct ShaperCounters {
  // --- sender side (publish) ---
  std::uint64_t sent = 0;                 ///< sends accepted and counted in the budget
  std::uint64_t refused_over_budget = 0;  ///< returned over_budget
  std::uint64_t refused_too_large = 0;    ///< returned payload_too_large (policy refuse)
  std::uint64_t truncated = 0;            ///< cut to the size limit, kPacketTruncated set
  std::uint64_t refused_closed = 0;       ///< returned closed
  std::uint64_t queue_overflow = 0;       ///< returned queue_full (send queue at queue_limit)
  std::uint64_t lost_on_send = 0;         ///< lost by the loss model, side: sender
  std::uint64_t rate_delayed = 0;         ///< held in the send queue by the rate limit
  std::uint64_t handed_to_inner = 0;      ///< accepted by the inner channel
  std::uint64_t inner_failed = 0;         ///< the inner channel refused (budget refunded)
  std::uint64_t dropped_at_close = 0;     ///< still queued (either side) when closed
  // --- receiver side (take / pump) ---
  std::uint64_t received = 0;                ///< packets taken from the inner channel
  std::uint64_t partitioned = 0;             ///< dropped: the sender is unreachable from here
  std::uint64_t lost_on_receive = 0;         ///< lost by the loss model, side: receiver
  std::uint64_t duplicated = 0;              ///< extra copies made
  std::uint64_t corrupted = 0;               ///< copies with one bit flipped
  std::uint64_t delayed = 0;                 ///< copies held with a delay > 0
  std::uint64_t reordered = 0;               ///< copies delivered before an earlier arrival of
                                             ///< the same sender
  std::uint64_t receive_queue_overflow = 0;  ///< dropped: delay line at queue_limit
  std::uint64_t delivered = 0;               ///< copies handed to take()
};

/// Every counter as (name, value), names as the struct fields, in declaration order.
std::vector<std::pair<std::string, std::uint64_t>> counters_as_list(const ShaperCounters& c);

}  // namespace tacit

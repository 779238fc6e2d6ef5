#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace tacit {

/// Result of a hot-path transport call. Every value but `ok` means the packet was NOT sent.
enum class TransportStatus : std::uint8_t {
  ok = 0,
  invalid_argument,   ///< e.g. an empty payload where one is required
  payload_too_large,  ///< payload over the size limit (refused, not truncated)
  over_budget,        ///< the team budget is used up (netem shaper)
  queue_full,         ///< a bounded send queue is full (netem shaper)
  closed,             ///< the channel was closed
  backend_error,      ///< the DDS vendor returned an error; see the log
};

const char* to_string(TransportStatus s);

/// Thrown by set-up calls (creating a transport, opening a channel) with a message that says
/// what failed and why. The hot path never throws.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tacit

#include "tacit/netem/counters.hpp"

namespace tacit {

std::vector<std::pair<std::string, std::uint64_t>> counters_as_list(const ShaperCounters& c) {
  return {
      {"sent", c.sent},
      {"refused_over_budget", c.refused_over_budget},
      {"refused_too_large", c.refused_too_large},
      {"truncated", c.truncated},
      {"refused_closed", c.refused_closed},
      {"queue_overflow", c.queue_overflow},
      {"lost_on_send", c.lost_on_send},
      {"rate_delayed", c.rate_delayed},
      {"handed_to_inner", c.handed_to_inner},
      {"inner_failed", c.inner_failed},
      {"dropped_at_close", c.dropped_at_close},
      {"received", c.received},
      {"partitioned", c.partitioned},
      {"lost_on_receive", c.lost_on_receive},
      {"duplicated", c.duplicated},
      {"corrupted", c.corrupted},
      {"delayed", c.delayed},
      {"reordered", c.reordered},
      {"receive_queue_overflow", c.receive_queue_overflow},
      {"delivered", c.delivered},
  };
}

}  // namespace tacit

#pragma once
// The team budget as the GameController keeps it: one shared count of every packet sent by every
// robot of the team. Injected into each robot's shaper by the lockstep simulator; when present it
// is the authority (the shapers' local counts of heard packets are then informative only).
#include <cstdint>
#include <limits>
#include <mutex>

namespace tacit {

class TeamBudgetLedger {
 public:
  /// Limit value meaning "no limit" (the perfect-communication lower bound).
  static constexpr std::uint64_t kUnlimited = std::numeric_limits<std::uint64_t>::max();

  TeamBudgetLedger() = default;
  TeamBudgetLedger(const TeamBudgetLedger&) = delete;
  TeamBudgetLedger& operator=(const TeamBudgetLedger&) = delete;

  /// Counts one send if fewer than `limit` were counted so far; returns whether it was counted
  /// (false: over budget, nothing changes). Thread-safe.
  bool try_consume(std::uint64_t limit);
  /// Takes back one counted send (the network refused it, so the GameController never saw it).
  /// Returns false, changing nothing, when nothing was counted.
  bool refund();
  /// Packets counted so far.
  std::uint64_t used() const;
  /// limit − used, 0 when used >= limit; kUnlimited for an unlimited limit.
  std::uint64_t remaining(std::uint64_t limit) const;
  /// Number of try_consume() calls refused.
  std::uint64_t refused() const;

 private:
  mutable std::mutex mutex_;
  std::uint64_t used_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace tacit

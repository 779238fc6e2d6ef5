#pragma once
// A count of a team's packets against its budget. Two uses:
//  - the simulator's GameController: one ledger shared by every robot's shaper counts every send
//    of the team exactly (try_consume);
//  - a robot's own view (tacitd): its shaper counts its sends (try_consume) and its packet path
//    notes every valid teammate packet it heard (note_heard) — lost packets are missing from it.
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
  /// Counts one teammate packet heard (a robot's own view; never refused: it was sent).
  /// Thread-safe.
  void note_heard();
  /// Takes back one counted send (the network refused it, so the GameController never saw it).
  /// Returns false, changing nothing, when nothing was counted.
  bool refund();
  /// Packets counted so far.
  std::uint64_t used() const;
  /// limit − used, 0 when used >= limit; kUnlimited for an unlimited limit.
  std::uint64_t remaining(std::uint64_t limit) const;
  /// Number of try_consume() calls refused.
  std::uint64_t refused() const;
  /// Packets counted by note_heard() (included in used()).
  std::uint64_t heard() const;

 private:
  mutable std::mutex mutex_;
  std::uint64_t used_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t heard_ = 0;
};

}  // namespace tacit

#include "tacit/netem/budget_ledger.hpp"

namespace tacit {

bool TeamBudgetLedger::try_consume(std::uint64_t limit) {
  std::lock_guard lock(mutex_);
  if (used_ >= limit) {
    ++refused_;
    return false;
  }
  ++used_;
  return true;
}

void TeamBudgetLedger::note_heard() {
  std::lock_guard lock(mutex_);
  ++used_;
  ++heard_;
}

bool TeamBudgetLedger::refund() {
  std::lock_guard lock(mutex_);
  if (used_ <= heard_) return false;  // nothing of ours counted
  --used_;
  return true;
}

std::uint64_t TeamBudgetLedger::used() const {
  std::lock_guard lock(mutex_);
  return used_;
}

std::uint64_t TeamBudgetLedger::remaining(std::uint64_t limit) const {
  if (limit == kUnlimited) return kUnlimited;
  std::lock_guard lock(mutex_);
  return used_ >= limit ? 0 : limit - used_;
}

std::uint64_t TeamBudgetLedger::heard() const {
  std::lock_guard lock(mutex_);
  return heard_;
}

std::uint64_t TeamBudgetLedger::refused() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

}  // namespace tacit

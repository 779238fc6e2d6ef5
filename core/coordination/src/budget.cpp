#include "tacit/core/budget.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tacit {

std::string_view to_string(BudgetSharing sharing) {
  return sharing == BudgetSharing::team ? "team" : "per_robot";
}

void validate(const BudgetParams& p) {
  if (p.team_budget <= 0) throw std::invalid_argument("BudgetParams: team_budget must be > 0");
  if (!std::isfinite(p.match_duration) || !(p.match_duration > 0.0)) {
    throw std::invalid_argument("BudgetParams: match_duration must be finite and > 0");
  }
  if (p.team_size <= 0) throw std::invalid_argument("BudgetParams: team_size must be > 0");
  if (p.priority_credit < 0)
    throw std::invalid_argument("BudgetParams: priority_credit must be >= 0");
  if (p.messages_per_extra_minute <= 0)
    throw std::invalid_argument("BudgetParams: messages_per_extra_minute must be > 0");
  if (p.start_packets < 0) throw std::invalid_argument("BudgetParams: start_packets must be >= 0");
  if (p.priority_reserve < 0 || p.priority_reserve > p.normal_reserve ||
      p.normal_reserve >= p.team_budget) {
    throw std::invalid_argument(
        "BudgetParams: need 0 <= priority_reserve <= normal_reserve < team_budget");
  }
  if (p.sharing != BudgetSharing::team && p.sharing != BudgetSharing::per_robot) {
    throw std::invalid_argument("BudgetParams: unknown sharing mode");
  }
}

BudgetManager::BudgetManager(const BudgetParams& params, int robot_index)
    : params_(params), robot_index_(robot_index) {
  validate(params_);
  if (robot_index < 0 || robot_index >= params_.team_size) {
    throw std::invalid_argument("BudgetManager: robot_index must be in [0, team_size)");
  }
  if (params_.sharing == BudgetSharing::per_robot) {
    phase_ = params_.match_duration / paced() * robot_index / params_.team_size;
  }
}

int BudgetManager::own_quota() const {
  const int b = total_budget();
  if (params_.sharing == BudgetSharing::team) return b;
  const int n = params_.team_size;
  return b / n + (robot_index_ < b % n ? 1 : 0);
}

double BudgetManager::total_duration() const {
  return params_.match_duration +
         60.0 * static_cast<double>(extension_) / params_.messages_per_extra_minute;
}

void BudgetManager::set_reported_remaining(int remaining) {
  remaining = std::max(0, remaining);
  if (last_report_ && remaining > *last_report_) {
    const int per = params_.messages_per_extra_minute;
    extension_ += (remaining - *last_report_ + per - 1) / per * per;
  }
  last_report_ = remaining;
  reported_ = Report{remaining, own_sent_};
}

std::optional<int> BudgetManager::reported_remaining() const {
  if (!reported_) return std::nullopt;
  return reported_->remaining - (own_sent_ - reported_->own_sent_at);
}

int BudgetManager::normal_reserve() const {
  if (params_.sharing == BudgetSharing::team) return params_.normal_reserve;
  const int n = params_.team_size;
  return std::min(own_quota(), (params_.normal_reserve + n - 1) / n);
}

double BudgetManager::remaining_fraction(double now) const {
  return std::clamp(1.0 - now / total_duration(), 0.0, 1.0);
}

int BudgetManager::paced() const {
  const int n = params_.team_size;
  return std::max(1, total_budget() / n - normal_reserve());
}

int BudgetManager::start_packets() const {
  if (params_.sharing == BudgetSharing::team) return 0;
  return std::min(params_.start_packets, normal_reserve());
}

double BudgetManager::floating_limit(double now) const {
  if (params_.sharing == BudgetSharing::team) {
    const double reserve = normal_reserve();
    return reserve + (own_quota() - reserve) * remaining_fraction(now);
  }
  const double spendable = paced();
  return (own_quota() - spendable - start_packets()) +
         spendable * remaining_fraction(now - phase_);
}

bool BudgetManager::may_send(double now, Priority p, int team_packets_used) const {
  if (!std::isfinite(now)) throw std::invalid_argument("BudgetManager: now is not finite");
  if (team_packets_used < 0) {
    throw std::invalid_argument("BudgetManager: team_packets_used must be >= 0");
  }
  int team_used = std::max(team_packets_used, own_sent_);
  if (const std::optional<int> b = reported_remaining()) {
    if (*b <= 0) return false;
    if (*b <= (p == Priority::priority ? params_.priority_reserve : params_.normal_reserve))
      return false;
    team_used = std::max(team_used, total_budget() - *b);
  }
  if (team_used >= total_budget()) return false;
  const int used = params_.sharing == BudgetSharing::team ? team_used : own_sent_;
  const int remaining = own_quota() - used;
  if (p == Priority::priority) {
    const int floor = params_.sharing == BudgetSharing::team ? params_.priority_reserve : 0;
    return remaining > floor && remaining > floating_limit(now) - params_.priority_credit;
  }
  // remaining > 0 as well: with a share of 1 or 2 packets the limit can drop below 0.
  return remaining > 0 && remaining > floating_limit(now);
}

void BudgetManager::on_sent(double /*now*/) {
  ++own_sent_;
}

}  // namespace tacit

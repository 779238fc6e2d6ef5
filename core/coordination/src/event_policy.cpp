#include "tacit/core/event_policy.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tacit {
namespace {

constexpr EventReason kAllReasons[] = {
    kReasonPeriodic, kReasonBallFound, kReasonBallLost,   kReasonGameState, kReasonRoleChange,
    kReasonFallen,   kReasonPenalized, kReasonModelDrift, kReasonBallMoved, kReasonRecovered,
    kReasonHello,    kReasonAnswer,    kReasonStriker,    kReasonRepair};

bool above(double value, double threshold) {
  return value > threshold;
}  // false for NaN

}  // namespace

std::string_view to_string(Priority p) {
  return p == Priority::priority ? "priority" : "normal";
}

Priority priority_of(EventReason reason) {
  switch (reason) {
    case kReasonGameState:
    case kReasonFallen:
    case kReasonPenalized:
    case kReasonRecovered:
    case kReasonBallFound:
    case kReasonHello:
    case kReasonAnswer:
    case kReasonStriker:
      return Priority::priority;
    default:
      return Priority::normal;
  }
}

Priority priority_of_mask(std::uint16_t reasons) {
  for (EventReason r : kAllReasons) {
    if ((reasons & r) && priority_of(r) == Priority::priority) return Priority::priority;
  }
  return Priority::normal;
}

std::string_view to_string(EventReason reason) {
  switch (reason) {
    case kReasonNone:
      return "none";
    case kReasonPeriodic:
      return "periodic";
    case kReasonBallFound:
      return "ball_found";
    case kReasonBallLost:
      return "ball_lost";
    case kReasonGameState:
      return "game_state";
    case kReasonRoleChange:
      return "role_change";
    case kReasonFallen:
      return "fallen";
    case kReasonPenalized:
      return "penalized";
    case kReasonModelDrift:
      return "model_drift";
    case kReasonBallMoved:
      return "ball_moved";
    case kReasonRecovered:
      return "recovered";
    case kReasonHello:
      return "hello";
    case kReasonAnswer:
      return "answer";
    case kReasonStriker:
      return "striker";
    case kReasonRepair:
      return "repair";
  }
  return "unknown";
}

std::string describe_reasons(std::uint16_t reasons) {
  std::string out;
  for (int bit = 0; bit < 16; ++bit) {
    const auto r = static_cast<std::uint16_t>(1u << bit);
    if (!(reasons & r)) continue;
    if (!out.empty()) out += '|';
    out += to_string(static_cast<EventReason>(r));
  }
  return out.empty() ? "none" : out;
}

void validate(const EventParams& p) {
  for (double v : {p.min_interval, p.priority_min_interval, p.ball_found_after,
                   p.pose_drift_threshold, p.ball_drift_threshold}) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument("EventParams: every value must be finite and >= 0");
    }
  }
}

EventSnapshot make_snapshot(const LocalModel& lm, GameState game_state, RoleId role,
                            double pose_drift, double ball_drift, bool role_mismatch) {
  EventSnapshot s;
  s.time = lm.time;
  s.game_state = game_state;
  s.role = role;
  s.fallen = lm.self.fallen;
  s.penalized = lm.self.penalized;
  s.ball_valid = lm.ball.valid;
  s.pose_drift = pose_drift;
  s.ball_drift = ball_drift;
  s.role_mismatch = role_mismatch;
  return s;
}

std::uint16_t detect_events(const EventSnapshot* prev, const EventSnapshot& now,
                            double ball_lost_since, const EventParams& p) {
  std::uint16_t r = kReasonNone;
  if (prev) {
    if (now.game_state != prev->game_state) r |= kReasonGameState;
    if (now.role != prev->role) r |= kReasonRoleChange;
    if (now.fallen && !prev->fallen) r |= kReasonFallen;
    if (now.penalized && !prev->penalized) r |= kReasonPenalized;
    if ((prev->fallen && !now.fallen) || (prev->penalized && !now.penalized)) {
      r |= kReasonRecovered;
    }
    if (prev->ball_valid && !now.ball_valid) r |= kReasonBallLost;
    if (!prev->ball_valid && now.ball_valid && std::isfinite(ball_lost_since) &&
        now.time - ball_lost_since >= p.ball_found_after) {
      r |= kReasonBallFound;
    }
  }
  if (now.role_mismatch) r |= kReasonRoleChange;
  if (above(now.pose_drift, p.pose_drift_threshold)) r |= kReasonModelDrift;
  if (now.ball_valid && above(now.ball_drift, p.ball_drift_threshold)) r |= kReasonBallMoved;
  return r;
}

EventPolicy::EventPolicy(const EventParams& params) : params_(params) {
  validate(params_);
}

EventDecision EventPolicy::update(const EventSnapshot& now) {
  if (!std::isfinite(now.time)) throw std::invalid_argument("EventPolicy: time is not finite");
  if (previous_ && now.time < previous_->time) {
    throw std::invalid_argument("EventPolicy: time went backwards");
  }
  const EventSnapshot* prev = previous_ ? &*previous_ : nullptr;
  pending_ |= detect_events(prev, now, ball_lost_since_, params_) & ~params_.ignored_reasons;
  // Track since when the ball is lost (the first snapshot without a ball starts the clock).
  if (!now.ball_valid && (!prev || prev->ball_valid)) ball_lost_since_ = now.time;
  if (now.ball_valid) ball_lost_since_ = kNever;
  previous_ = now;

  EventDecision d;
  d.reasons = pending_;
  d.priority = priority_of_mask(pending_);
  const double interval =
      d.priority == Priority::priority ? params_.priority_min_interval : params_.min_interval;
  d.send = pending_ != kReasonNone && now.time - last_sent_ >= interval;
  return d;
}

void EventPolicy::on_sent(double now) {
  pending_ = kReasonNone;
  last_sent_ = now;
}

FixedRatePolicy::FixedRatePolicy(double period, double phase, int max_sends)
    : period_(period), phase_(phase), max_sends_(max_sends) {
  if (!std::isfinite(period) || !(period > 0.0)) {
    throw std::invalid_argument("FixedRatePolicy: period must be finite and > 0");
  }
  if (!std::isfinite(phase) || phase < 0.0) {
    throw std::invalid_argument("FixedRatePolicy: phase must be finite and >= 0");
  }
  if (max_sends < 0) throw std::invalid_argument("FixedRatePolicy: max_sends must be >= 0");
}

FixedRatePolicy FixedRatePolicy::for_budget(double match_duration, int team_size, int team_budget,
                                            int robot_index) {
  if (!std::isfinite(match_duration) || !(match_duration > 0.0)) {
    throw std::invalid_argument("FixedRatePolicy: match_duration must be finite and > 0");
  }
  if (team_size <= 0) throw std::invalid_argument("FixedRatePolicy: team_size must be > 0");
  if (team_budget <= 0) throw std::invalid_argument("FixedRatePolicy: team_budget must be > 0");
  if (robot_index < 0 || robot_index >= team_size) {
    throw std::invalid_argument("FixedRatePolicy: robot_index must be in [0, team_size)");
  }
  const double period = match_duration * team_size / team_budget;
  const double phase = period * robot_index / team_size;
  const int share = team_budget / team_size + (robot_index < team_budget % team_size ? 1 : 0);
  return FixedRatePolicy(period, phase, share);
}

double FixedRatePolicy::next_due() const {
  if (sent_ >= max_sends_) return std::numeric_limits<double>::infinity();
  return phase_ + static_cast<double>(next_slot_) * period_;
}

bool FixedRatePolicy::due(double now) const {
  return now >= next_due();
}

void FixedRatePolicy::on_sent(double now) {
  ++sent_;
  // First slot strictly after `now`; at least the one after the current slot.
  long long after = static_cast<long long>(std::floor((now - phase_) / period_)) + 1;
  if (after < next_slot_ + 1) after = next_slot_ + 1;
  next_slot_ = after;
}

}  // namespace tacit

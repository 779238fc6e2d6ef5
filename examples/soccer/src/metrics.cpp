#include "tacit/soccer/metrics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tacit/soccer/sim_params.hpp"

namespace tacit::soccer {

RoleTrace::RoleTrace(int team_size) : n_(team_size) {
  if (team_size < 1 || team_size > kMaxPlayers) {
    throw std::invalid_argument("RoleTrace: team size must be in 1..7, got " +
                                std::to_string(team_size));
  }
}

void RoleTrace::reserve(std::size_t ticks) {
  const std::size_t n = static_cast<std::size_t>(n_);
  dt_.reserve(ticks);
  playing_.reserve(ticks);
  roles_.reserve(ticks * n);
  on_field_.reserve(ticks * n);
  active_.reserve(ticks * n);
  assignments_.reserve(ticks * n * n);
  nearest_.reserve(ticks);
  inputs_.reserve(ticks);
  sent_.reserve(ticks);
}

void RoleTrace::add_tick(double dt, bool playing, std::span<const RoleId> roles,
                         std::span<const bool> on_field, std::span<const bool> active,
                         std::span<const RoleId> assignments, int nearest_to_ball,
                         std::optional<bool> inputs_agree, int team_packets) {
  const std::size_t n = static_cast<std::size_t>(n_);
  if (!std::isfinite(dt) || dt <= 0.0) throw std::invalid_argument("RoleTrace: dt must be > 0");
  if (team_packets < 0) throw std::invalid_argument("RoleTrace::add_tick: team_packets < 0");
  if (nearest_to_ball < 0 || nearest_to_ball > n_) {
    throw std::invalid_argument("RoleTrace::add_tick: nearest_to_ball must be in 0..team size");
  }
  if (roles.size() != n || on_field.size() != n || active.size() != n ||
      assignments.size() != n * n) {
    throw std::invalid_argument("RoleTrace::add_tick: spans must have the team size (n, n*n)");
  }
  auto check = [](RoleId r) {
    if (r != kNoRole && !role_from_id(r)) {
      throw std::invalid_argument("RoleTrace::add_tick: invalid role id " + std::to_string(r));
    }
  };
  for (RoleId r : roles) check(r);
  for (RoleId r : assignments) check(r);
  dt_.push_back(dt);
  playing_.push_back(playing ? 1 : 0);
  for (std::size_t i = 0; i < n; ++i) {
    roles_.push_back(static_cast<std::int8_t>(roles[i]));
    on_field_.push_back(on_field[i] ? 1 : 0);
    active_.push_back(active[i] && on_field[i] ? 1 : 0);
  }
  for (RoleId r : assignments) assignments_.push_back(static_cast<std::int8_t>(r));
  nearest_.push_back(static_cast<std::int8_t>(nearest_to_ball));
  inputs_.push_back(static_cast<std::int8_t>(inputs_agree ? (*inputs_agree ? 1 : 0) : -1));
  sent_.push_back(team_packets > 0 ? 1 : 0);
}

std::optional<bool> RoleTrace::inputs_agree(std::size_t tick) const {
  if (tick >= dt_.size()) throw std::out_of_range("RoleTrace: tick out of range");
  if (inputs_[tick] < 0) return std::nullopt;
  return inputs_[tick] != 0;
}

int RoleTrace::nearest_to_ball(std::size_t tick) const {
  if (tick >= dt_.size()) throw std::out_of_range("RoleTrace: tick out of range");
  return nearest_[tick];
}

std::size_t RoleTrace::at(std::size_t tick, int robot) const {
  if (tick >= dt_.size() || robot < 1 || robot > n_) {
    throw std::out_of_range("RoleTrace: tick or robot out of range");
  }
  return tick * static_cast<std::size_t>(n_) + static_cast<std::size_t>(robot - 1);
}

RoleId RoleTrace::role(std::size_t tick, int robot) const {
  return roles_[at(tick, robot)];
}
bool RoleTrace::on_field(std::size_t tick, int robot) const {
  return on_field_[at(tick, robot)] != 0;
}
bool RoleTrace::active(std::size_t tick, int robot) const {
  return active_[at(tick, robot)] != 0;
}
RoleId RoleTrace::assigned(std::size_t tick, int robot, int of) const {
  const std::size_t row = at(tick, robot);
  if (of < 1 || of > n_) throw std::out_of_range("RoleTrace: robot out of range");
  return assignments_[row * static_cast<std::size_t>(n_) + static_cast<std::size_t>(of - 1)];
}

namespace {

/// The robot `robot` assigned the striker role at `tick` (the first, robots 1..n), 0 for none.
int striker_in_view(const RoleTrace& trace, std::size_t tick, int robot) {
  for (int of = 1; of <= trace.team_size(); ++of)
    if (trace.assigned(tick, robot, of) == to_role_id(Role::striker)) return of;
  return 0;
}

}  // namespace

RoleMetrics compute_role_metrics(const RoleTrace& trace) {
  RoleMetrics m;
  const int n = trace.team_size();
  double window_seconds = 0.0, window_split_seconds = 0.0;  // the open window (file comment)
  double gap = 0.0;                                         // play since the team's last packet
  for (std::size_t t = 0; t < trace.ticks(); ++t) {
    if (!trace.playing(t)) continue;
    const double dt = trace.dt(t);
    m.playing_seconds += dt;
    if (trace.team_sent(t)) {
      gap = 0.0;
    } else {
      const bool silent = gap > kTeamSilence + 1e-9;
      gap += dt;
      // Once the gap is a silence it counts whole: all of it the first time, then tick by tick.
      if (gap > kTeamSilence + 1e-9) m.silence_seconds += silent ? dt : gap;
    }
    std::array<int, kRoleCount> holders{};
    for (int r = 1; r <= n; ++r) {
      const RoleId role = trace.role(t, r);
      if (trace.on_field(t, r) && role != kNoRole) ++holders[static_cast<std::size_t>(role)];
    }
    for (std::size_t k = 0; k < kRoleCount; ++k) {
      if (holders[k] >= 2) m.overlap_seconds[k] += dt;
    }
    if (holders[static_cast<std::size_t>(Role::striker)] != 1) m.strikers_not_one_seconds += dt;
    int first = 0;
    bool agree = true;
    bool striker_split = false;
    int first_striker = 0;
    for (int r = 1; r <= n; ++r) {
      if (!trace.active(t, r)) continue;
      const int striker = striker_in_view(trace, t, r);
      if (first == 0) {
        first = r;
        first_striker = striker;
        continue;
      }
      striker_split = striker_split || striker != first_striker;
      for (int of = 1; of <= n && agree; ++of) {
        if (trace.assigned(t, r, of) != trace.assigned(t, first, of)) agree = false;
      }
    }
    if (agree) m.agreement_seconds += dt;
    if (striker_split) m.striker_split_seconds += dt;
    window_seconds += dt;
    if (!agree) window_split_seconds += dt;
    if (window_seconds >= kAgreementWindow - 1e-9) {  // 300 ticks of 1/30 s sum to 10 − ε
      ++m.windows;
      const double agreement = 1.0 - window_split_seconds / window_seconds;
      if (agreement < kWindowAgreement - 1e-9) ++m.split_windows;  // exactly 0.9 is not below
      window_seconds = window_split_seconds = 0.0;
    }
    if (const std::optional<bool> inputs = trace.inputs_agree(t)) {
      m.inputs_known_seconds += dt;
      if (!*inputs) m.inputs_differ_seconds += dt;
      if (!agree) (*inputs ? m.split_when_agree_seconds : m.split_when_differ_seconds) += dt;
    }
    if (const int near = trace.nearest_to_ball(t); near != 0) {
      m.nearest_seconds += dt;
      if (trace.role(t, near) == to_role_id(Role::striker)) m.nearest_striker_seconds += dt;
    }
  }
  if (m.windows > 0) m.split_windows_fraction = static_cast<double>(m.split_windows) / m.windows;
  if (m.nearest_seconds > 0.0) m.nearest_is_striker = m.nearest_striker_seconds / m.nearest_seconds;
  if (m.inputs_known_seconds > 0.0)
    m.inputs_differ = m.inputs_differ_seconds / m.inputs_known_seconds;
  if (m.inputs_differ_seconds > 0.0)
    m.split_given_differ = m.split_when_differ_seconds / m.inputs_differ_seconds;
  if (m.playing_seconds > 0.0) {
    const double minutes = m.playing_seconds / 60.0;
    for (std::size_t k = 0; k < kRoleCount; ++k) {
      m.overlap_s_per_min[k] = m.overlap_seconds[k] / minutes;
      m.overlap_total_s_per_min += m.overlap_s_per_min[k];
    }
    m.agreement = m.agreement_seconds / m.playing_seconds;
    m.strikers_not_one = m.strikers_not_one_seconds / m.playing_seconds;
    m.striker_split = m.striker_split_seconds / m.playing_seconds;
    m.team_silence = m.silence_seconds / m.playing_seconds;
  } else {
    m.agreement = 1.0;
  }
  return m;
}

}  // namespace tacit::soccer

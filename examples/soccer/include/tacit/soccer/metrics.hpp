#pragma once
// Coordination metrics of one match, from the per-tick role trace.
//
// Role overlap (the paper's "multiple role periods"): for each role, the time during which two
// or more robots of our team hold that role at the same instant. Only playing ticks count; an
// instant counts once however many robots share the role; penalised robots (off the field) do
// not count, fallen ones do (they still hold their role). Reported per minute of play:
//   overlap_s_per_min[role] = (sum of dt over playing ticks with >= 2 holders) / (playing s / 60).
//   overlap_total_s_per_min = sum over roles of overlap_s_per_min.
// Agreement: fraction of playing time during which every *active* agent (on the field and not
// fallen) computed the same assignment for the whole team (AgentOutput::team_roles). Fewer than
// two active agents count as agreement.
// Nearest is striker: fraction of the playing time with a known nearest field player (the
// active robot, goalie excluded, truly nearest to the ball; the simulator knows the truth)
// during which that robot held the striker role itself. It measures whether the team's one
// striker is the right one, which overlap does not: a team that always agrees on the wrong
// robot has no overlap and a low value here. 0 when no tick had a nearest player.
// Strikers ≠ 1: fraction of playing time in which no robot on the field, or several, held the
// striker role (the ball unplayed, or contested by teammates).
// Striker split: fraction of playing time in which the active agents named different strikers
// (or some none) in their assignments — the part of the disagreement about who plays the ball.
// Split windows: the playing time cut into consecutive windows of kAgreementWindow seconds (a
// last, shorter one is dropped); the fraction of them whose agreement is below
// kWindowAgreement. It is the README demo's "agreement >= 0.9 in the last 10 s" asked of every
// 10 s of a match: a run of the demo misses that target about this often. 0 without a window.
// Shared inputs (modes whose agents report an inputs digest, MatchAgent::inputs_digest): the
// fraction of playing time in which the active agents' digests differed (they coordinated on
// different team tables, e.g. while a lost event was not yet repaired), and how often the
// assignment split (no agreement) while they differed and while they were equal. Ticks without
// digests are not counted.
// Team silence: the fraction of playing time in gaps of more than kTeamSilence seconds of play
// between two ticks in which the team sent a packet (each such gap counted whole). A record a
// robot lost is repaired by the next packet it hears (every packet relays what a teammate may
// lack); in a silence no packet comes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "tacit/core/roles.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit::soccer {

/// s of play per window of the split-windows metric (file comment).
inline constexpr double kAgreementWindow = 10.0;
/// A window whose agreement is below this is split.
inline constexpr double kWindowAgreement = 0.9;
/// s of play without a team packet after which the team is silent (team_silence).
inline constexpr double kTeamSilence = 2.0;

/// The per-tick record of our team. Roles are tacit::Role values as RoleId (kNoRole = none).
class RoleTrace {
 public:
  /// Throws std::invalid_argument unless 1 <= team_size <= 7.
  explicit RoleTrace(int team_size);

  /// Appends one tick of duration `dt` (> 0, finite; else std::invalid_argument).
  /// `roles[i]` is robot i+1's own role; `on_field[i]` false while penalised; `active[i]` false
  /// while penalised or fallen; `assignments` holds team_size rows of team_size roles: row i is
  /// what robot i+1 computed for robots 1..n. Every span must have the team size (rows: n*n),
  /// else std::invalid_argument. `nearest_to_ball` is the robot (1..n) truly nearest to the
  /// ball among the active field players, 0 if none or unknown (std::invalid_argument outside
  /// 0..n).
  /// `inputs_agree`: whether the active agents' inputs digests were equal (nullopt: no digests).
  /// `team_packets`: packets the team sent in the tick (>= 0, else std::invalid_argument).
  void add_tick(double dt, bool playing, std::span<const RoleId> roles,
                std::span<const bool> on_field, std::span<const bool> active,
                std::span<const RoleId> assignments, int nearest_to_ball = 0,
                std::optional<bool> inputs_agree = std::nullopt, int team_packets = 0);

  int team_size() const { return n_; }
  std::size_t ticks() const { return dt_.size(); }
  double dt(std::size_t tick) const { return dt_[tick]; }
  bool playing(std::size_t tick) const { return playing_[tick] != 0; }
  RoleId role(std::size_t tick, int robot) const;  ///< robot 1..n
  bool on_field(std::size_t tick, int robot) const;
  bool active(std::size_t tick, int robot) const;
  /// What `robot` computed for `of` at `tick` (robots 1..n).
  RoleId assigned(std::size_t tick, int robot, int of) const;
  /// The nearest field player recorded at `tick` (0: none).
  int nearest_to_ball(std::size_t tick) const;
  /// Whether the active agents' inputs agreed at `tick` (nullopt: not recorded).
  std::optional<bool> inputs_agree(std::size_t tick) const;
  /// Whether the team sent a packet at `tick`.
  bool team_sent(std::size_t tick) const { return sent_[tick] != 0; }
  void reserve(std::size_t ticks);

 private:
  std::size_t at(std::size_t tick, int robot) const;
  int n_;
  std::vector<double> dt_;
  std::vector<std::uint8_t> playing_;
  std::vector<std::int8_t> roles_;
  std::vector<std::uint8_t> on_field_;
  std::vector<std::uint8_t> active_;
  std::vector<std::int8_t> assignments_;
  std::vector<std::int8_t> nearest_;
  std::vector<std::int8_t> inputs_;  ///< −1 unknown, 0 differ, 1 agree
  std::vector<std::uint8_t> sent_;   ///< 1: the team sent a packet in the tick
};

struct RoleMetrics {
  double playing_seconds = 0.0;
  std::array<double, kRoleCount> overlap_seconds{};    ///< index = tacit::Role value
  std::array<double, kRoleCount> overlap_s_per_min{};  ///< 0 when nothing was played
  double overlap_total_s_per_min = 0.0;
  double agreement_seconds = 0.0;
  double agreement = 0.0;        ///< agreement_seconds / playing_seconds; 1 when nothing was played
  double nearest_seconds = 0.0;  ///< playing time with a nearest field player
  double nearest_striker_seconds = 0.0;    ///< ... during which it held the striker role
  double nearest_is_striker = 0.0;         ///< their ratio; 0 when nearest_seconds is 0
  double strikers_not_one_seconds = 0.0;   ///< playing time with no striker or several
  double strikers_not_one = 0.0;           ///< ... / playing_seconds (0 when nothing was played)
  double striker_split_seconds = 0.0;      ///< playing time the agents named different strikers
  double striker_split = 0.0;              ///< ... / playing_seconds (0 when nothing was played)
  int windows = 0;                         ///< whole kAgreementWindow windows of play
  int split_windows = 0;                   ///< ... with agreement below kWindowAgreement
  double split_windows_fraction = 0.0;     ///< split_windows / windows (0 without a window)
  double inputs_known_seconds = 0.0;       ///< playing time with inputs digests
  double inputs_differ_seconds = 0.0;      ///< ... during which they differed
  double split_when_differ_seconds = 0.0;  ///< ... and the assignment split too
  double split_when_agree_seconds = 0.0;   ///< inputs equal, assignment split (should be 0)
  double inputs_differ = 0.0;       ///< inputs_differ_seconds / inputs_known_seconds (0 if none)
  double split_given_differ = 0.0;  ///< split_when_differ / inputs_differ_seconds (0 if none)
  /// Playing time in gaps between two team packets longer than kTeamSilence (each such gap
  /// whole; the play before the first packet counts as a gap), and its share of play (0 when
  /// nothing was played). A teammate's lost record is repaired by the next packet heard: in a
  /// silence there is none.
  double silence_seconds = 0.0;
  double team_silence = 0.0;
};

/// Computes the metrics defined in the file comment. Never fails.
RoleMetrics compute_role_metrics(const RoleTrace& trace);

}  // namespace tacit::soccer

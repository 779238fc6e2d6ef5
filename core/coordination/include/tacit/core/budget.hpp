#pragma once
// BudgetManager: may this robot send a team packet now, without the team ever exceeding its
// message budget (RoboCup SPL: 1200 packets per team per match, counted by the GameController)?
//
// Notation: B team budget, D match duration (s), N team size, t match time, r(t) = clamp(1 − t/D,
// 0, 1) the remaining fraction of the match, R_n / R_p the normal / priority reserves.
//
// Sharing::team (B-Human's floating limit on the team count). b = B − u, with u the team's usage
// as this robot knows it (own sends + heard; at least its own sends):
//   normal   allowed iff b > L(t) = R_n + (B − R_n)·r(t)   ("1200·r + 30·(1 − r)")
//   priority allowed iff b > R_p and b > L(t) − C
// The floating limit spreads the budget evenly over the match and keeps R_n packets, of which
// R_n − R_p may be spent by priority events only; priority events may run at most C packets
// (priority_credit) ahead of the floating limit, so a burst of them (claims, falls) borrows from
// the next normal sends instead of emptying the budget for the rest of the match. Guarantees:
//   - exact view, decisions one after another (u = the true count at each decision): the team
//     never exceeds B − R_p;
//   - exact view, all N robots deciding from the same count in the same instant: at most N
//     packets per instant, so the team never exceeds B − R_p − 1 + N, i.e. never exceeds B iff
//     R_p >= N − 1 (15 >= 6 for the SPL);
//   - lagging view (heard counts miss lost packets): NO bound — every robot believes the team
//     has spent less than it has, and the team overspends by roughly the packets it did not hear.
//
// Sharing::per_robot (default). Robot i owns the integer share q_i = ⌊B/N⌋ + [i < B mod N]
// (Σ q_i = B) and paces its own count s_i, with the per-robot normal reserve ρ_n = ⌈R_n / N⌉
// and no priority reserve (its own count is exact). Every robot spends at the same pace, S =
// ⌊B/N⌋ − ρ_n packets over the match, with its own phase φ_i = (i / N)·D / S:
//   L_i(t) = (q_i − S − A) + S·r(t − φ_i)
//   normal   allowed iff q_i − s_i > L_i(t)
//   priority allowed iff q_i − s_i > 0 and q_i − s_i > L_i(t) − C
// (L_i runs from q_i − A at the start down to q_i − S − A >= ρ_n − A >= 0 at the end). Robots that always have
// something to say send whenever their limit lets them: robot i at φ_i + k·D/S. Without the
// phase every robot's limit opened at the same instant, and the team sent N packets in one tick
// and then nothing for D/S seconds — a loss then waited that long for a repair; with different
// paces (shares of 172 and 171) the robots drift past each other. With one pace and the phases
// the team's sends are spread evenly, one every D/(N·S). A robot whose share is larger than
// ⌊B/N⌋ keeps the extra packet in its reserve (for priority events, or the end of the match).
// Start packets A = min(start_packets, ρ_n) come out of the reserve: L_i(t) is lowered by A, so
// the events every robot sends when the match starts (its first record) do not push its first
// paced send a whole period D/S later — without them the team sent N packets at the start and
// then nothing for D/S seconds, and a start packet lost to one robot waited that long for a
// repair.
// In both modes nothing is allowed once the known team usage u >= B.
//
// The GameController's count (set_reported_remaining). On an SPL field the GameController counts
// every team message it hears on the team port, lost ones included, and broadcasts the team's
// remaining messages g (TeamInfo.messageBudget) twice a second. While a report is known, with
// b = g − (own sends since the report):
//   nothing        allowed iff b <= 0;
//   normal         needs b > R_n   (the team's normal reserve);
//   priority       needs b > R_p   (R_p >= N − 1 covers the teammates deciding from the same,
//                                   up to 0.5 s old, figure);
// on top of the mode's own rule, where team sharing takes u = max(u, B' − b). Overtime: the
// GameController adds messagesPerTeamPerExtraMinute (60) per extra minute; a report that rises
// by x adds ⌈x / 60⌉·60 messages to B' = B + extensions and 60 s per 60 messages to D' (the
// floating limits and the per-robot shares are taken over B' and D'), so the added messages are
// paced over the added time instead of being spent at once. Without a report, B' = B + the
// extensions seen so far, D' likewise.
// Guarantee: s_i <= q_i always, hence Σ s_i <= B whatever the robots hear (lag, loss, or no
// network at all). The price: a quiet robot's share is not used by the others.
#include <algorithm>
#include <optional>
#include <string_view>

#include "tacit/core/event_policy.hpp"

namespace tacit {

enum class BudgetSharing : int { team = 0, per_robot = 1 };

/// "team" / "per_robot".
std::string_view to_string(BudgetSharing sharing);

struct BudgetParams {
  int team_budget = 1200;          ///< B: packets per team per match (SPL 2023)
  double match_duration = 1200.0;  ///< D: seconds of play the budget must last (2 × 600 s)
  int team_size = 7;               ///< N
  int normal_reserve = 30;         ///< R_n (B-Human)
  int priority_reserve = 15;       ///< R_p (B-Human), <= R_n
  /// C: packets priority sends may run ahead of the floating limit, >= 0. (B-Human's rule is
  /// C = B: priority events only stop at the reserve.)
  int priority_credit = 1200;
  BudgetSharing sharing = BudgetSharing::per_robot;
  /// A: per_robot sharing only, packets of a robot's reserve it may send at the start of the
  /// match on top of its pace (file comment), >= 0; at most ρ_n are used.
  int start_packets = 0;
  /// Messages the GameController adds per extra minute of overtime (SPL: 60), > 0.
  int messages_per_extra_minute = 60;
};

/// Throws std::invalid_argument unless B > 0, D > 0 (finite), N > 0, 0 <= R_p <= R_n < B.
void validate(const BudgetParams& params);

class BudgetManager {
 public:
  /// `robot_index` is 0..N−1 (player number − 1 in the SPL). Throws std::invalid_argument on
  /// invalid params or index.
  BudgetManager(const BudgetParams& params, int robot_index);

  /// True if a packet of priority `p` may be sent at match time `now` given the team's usage as
  /// this robot knows it (`team_packets_used`, e.g. Σ over teammates of the highest sequence
  /// number heard + own sends, or the GameController's count). Throws std::invalid_argument if
  /// `now` is not finite or `team_packets_used` < 0.
  bool may_send(double now, Priority p, int team_packets_used) const;

  /// Records one own send (call exactly once per packet actually sent). `now` is accepted for
  /// symmetry with the policies; the count is what matters.
  void on_sent(double now);

  int own_sent() const { return own_sent_; }

  /// The GameController's remaining team budget g (>= 0; negative counts as 0), heard now: the
  /// own sends from here on are subtracted until the next report (file comment).
  void set_reported_remaining(int remaining);
  /// No GameController (any more): the mode's own rule alone; extensions seen are kept.
  void clear_reported_remaining() { reported_.reset(); }
  /// b = g − own sends since the report, or std::nullopt without a report.
  std::optional<int> reported_remaining() const;
  /// Messages the GameController added for overtime (multiples of messages_per_extra_minute).
  int extension() const { return extension_; }
  /// B' = B + extension(); D' = D + 60 s per messages_per_extra_minute of extension.
  int total_budget() const { return params_.team_budget + extension_; }
  double total_duration() const;
  /// A restarted robot resumes the count of packets it sent earlier in the match (from its
  /// state file), so its share still bounds it. Negative values count as 0.
  void resume(int own_sent) { own_sent_ = std::max(own_sent_, std::max(0, own_sent)); }
  /// q_i in per_robot mode, B in team mode.
  int own_quota() const;
  /// Normal reserve in the active mode (R_n for team, ρ_n for per_robot).
  int normal_reserve() const;
  /// r(t) = clamp(1 − t/D, 0, 1).
  double remaining_fraction(double now) const;
  /// The floating limit L(t) of the active mode (remaining packets normal sends must stay above).
  double floating_limit(double now) const;
  /// φ_i of per_robot sharing (s, see the file comment: its limit lags the team's by this);
  /// 0 with team sharing.
  double phase() const { return phase_; }
  /// S of per_robot sharing: the packets every robot's floating limit releases over the match.
  int paced() const;
  /// A of per_robot sharing (min(start_packets, ρ_n)); 0 with team sharing.
  int start_packets() const;
  const BudgetParams& params() const { return params_; }
  int robot_index() const { return robot_index_; }

 private:
  BudgetParams params_;
  int robot_index_;
  double phase_ = 0.0;
  int own_sent_ = 0;
  struct Report {
    int remaining = 0;
    int own_sent_at = 0;
  };
  std::optional<Report> reported_;
  std::optional<int> last_report_;  ///< the previous g (extension tracking)
  int extension_ = 0;
};

}  // namespace tacit

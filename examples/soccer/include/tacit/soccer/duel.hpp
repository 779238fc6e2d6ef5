#pragma once
// Duels: two teams of tacit robots in one SoccerWorld (tacit-sim duel / league). Both teams are
// the same robots — bodies, perception noise, Psi, skills and behaviour — each with its own
// radio (own InprocBus, ManualClock, TeamBudgetLedger, shaped channels with its own team number
// and the same shaper profile) and its own budget; they differ only in the coordination mode.
//
// Sides: the home team (slot 0) plays Side::own, starts at the -x end and kicks off first; the
// away team (slot 1) plays Side::opponent. Sides and kick-off swap at half time
// (GameParams::swap_sides, forced on by run_duel). Every robot sees the field in its team's
// frame (own goal at -x, SoccerWorld::to_team_frame), so a mode cannot tell which end it plays.
//
// Seeds: duel_schedule pairs the matches: match 2j and 2j+1 both use derive_seed(seed, j); in
// 2j the first mode plays home, in 2j+1 away. Everything random (world, robots' perception,
// agents and channels) is seeded per slot, so the two matches of a pair differ only in which
// mode plays which slot. Per tick the runner does run_match's five steps for both teams (home
// first in each step), then the world steps with both teams' commands.
//
// duel.json (ordered keys):
//   {"config": {...},
//    "matches": [{"index": k, "pair": j, "seed": s, "sim_seconds": t, "playing_seconds": p,
//                 "home": TEAM, "away": TEAM}, ...],
//    "summary": {"modes": [A, B], "matches": K, "goal_difference": {"mean": m, "ci95": h},
//                "wins": w, "draws": d, "losses": l, "goals_for": gf, "goals_against": ga,
//                "teams": {"<A>": MEANS, "<B>": MEANS}}}
//   TEAM = {"mode", "team", "goals", "shots", "kicks", "kicks_connected", "possession",
//           "overlap_total_s_per_min", "striker_overlap_s_per_min", "agreement",
//           "packets_sent", "packets_refused", "packets_delivered", "max_payload_bytes",
//           "budget": N | null (mode without a budget), "falls", "penalties"}
//   The summary is from A's side (A = the first mode): goal difference = A's goals - B's per
//   match, mean and Student-t ci95 over the K matches; wins/draws/losses are A's; goals per
//   match. MEANS = {"goals", "shots", "possession", "overlap_total_s_per_min",
//   "striker_overlap_s_per_min", "agreement", "packets_sent"}: means over the K matches.
//   possession: fraction of the playing time in which the team touched the ball last. No wall
//   times: the file is byte-identical for the same seeds whatever --jobs.
// duel.md: the summary and one row per match.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tacit/core/coordination_mode.hpp"
#include "tacit/soccer/match.hpp"
#include "tacit/soccer/metrics.hpp"
#include "tacit/soccer/report.hpp"
#include "tacit/soccer/sim_params.hpp"

namespace tacit::soccer {

struct DuelConfig {
  SimParams sim;  ///< own_players must equal opponent_players; game.swap_sides is forced on
  std::array<CoordinationMode, 2> modes{CoordinationMode::event, CoordinationMode::event};
  std::uint64_t seed = 1;
  int team_budget = 1200;                       ///< per team
  std::array<std::uint16_t, 2> teams{5, 6};     ///< SPL team numbers, must differ
  std::shared_ptr<const ShaperProfile> shaper;  ///< per robot, both teams; nullptr: default
  /// Threads for the robots' steps of a tick (1..14; results identical for every value).
  int agent_threads = 1;
  int pair = 0;   ///< index of the seed pair (duel_schedule), reported only
  int index = 0;  ///< index of the match in its series, reported only
  /// Throws std::invalid_argument (or ShaperProfileError) naming the first bad field.
  void validate() const;
};

struct DuelTeamResult {
  std::string mode;
  std::uint16_t team = 0;
  bool budgeted = true;
  int goals = 0;
  int shots = 0;
  int kicks = 0;
  int kicks_connected = 0;
  double possession = 0.0;  ///< fraction of playing time it touched the ball last
  RoleMetrics roles;
  std::uint64_t packets_sent = 0;
  std::uint64_t packets_refused = 0;
  std::uint64_t packets_delivered = 0;
  std::size_t max_payload_bytes = 0;
  int falls = 0;
  int penalties = 0;
};

struct DuelResult {
  int index = 0;
  int pair = 0;
  std::uint64_t seed = 0;
  std::array<DuelTeamResult, 2> teams;  ///< [0] home, [1] away
  double sim_seconds = 0.0;
  double playing_seconds = 0.0;
  double wall_seconds = 0.0;  ///< not deterministic; not written to duel.json
};

/// Plays one duel. Throws std::invalid_argument on a bad config, and what the factory throws.
DuelResult run_duel(const DuelConfig& config, const AgentFactory& factory);

/// The K duels of `a` against `b` on `base`'s settings (K even, >= 2: std::invalid_argument
/// otherwise): match k has seed derive_seed(seed, k / 2), modes {a, b} for even k, {b, a} for odd.
std::vector<DuelConfig> duel_schedule(const DuelConfig& base, CoordinationMode a,
                                      CoordinationMode b, int matches, std::uint64_t seed);

/// Called after each finished duel (serialised), like run_matches' ProgressFn.
using DuelProgressFn =
    std::function<void(std::size_t done, std::size_t total, const DuelResult& result)>;

/// Runs every duel on min(jobs, duels) threads; results in config order (parallel.hpp's rules).
std::vector<DuelResult> run_duels(std::span<const DuelConfig> configs, const AgentFactory& factory,
                                  int jobs, const DuelProgressFn& progress = {});

/// The series of one pair of modes from `a`'s side.
struct DuelSummary {
  std::string a, b;
  int matches = 0;
  MeanCi goal_difference;  ///< a's goals - b's, per match
  int wins = 0, draws = 0, losses = 0;
  double goals_for = 0.0, goals_against = 0.0;  ///< a's, per match
  std::array<DuelTeamResult, 2> mean;           ///< per-mode means ([0] a, [1] b), see MEANS
};

/// Summarises the duels between modes `a` and `b` (each match must have one team of each; a
/// mode against itself: slot 0 of an even match, slot 1 of an odd one is `a`). Throws
/// std::invalid_argument on an empty series or a match of other modes.
DuelSummary summarize_duels(const std::string& a, const std::string& b,
                            std::span<const DuelResult> results);

/// A match's result from `a`'s side: its team index in `r` (the pair rule of summarize_duels).
std::size_t slot_of(const DuelResult& r, const std::string& a, const std::string& b);

nlohmann::ordered_json duel_team_json(const DuelTeamResult& t, int budget);
nlohmann::ordered_json duel_match_json(const DuelResult& r, int budget);
nlohmann::ordered_json duel_summary_json(const DuelSummary& s);
/// duel.json (schema in the file comment).
nlohmann::ordered_json duel_json(const nlohmann::json& config, std::span<const DuelResult> results,
                                 const DuelSummary& summary, int budget);
/// duel.md.
std::string duel_markdown(std::span<const DuelResult> results, const DuelSummary& summary,
                          const std::string& title);

}  // namespace tacit::soccer

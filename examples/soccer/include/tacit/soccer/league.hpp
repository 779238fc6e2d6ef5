#pragma once
// The league (tacit-sim league): every pair of modes plays K duels (duel.hpp's schedule, the
// same K / 2 seeds for every pair), and the table a RoboCup team reads.
//
// Table (one row per mode, sorted by points, then goal difference, then goals for, then the
// order of --modes): played, won, drawn, lost, goals for / against (totals), goal difference
// (total, and per match: mean and Student-t ci95 over all the mode's matches), points (3 for a
// win, 1 for a draw).
//
// league.json (ordered keys):
//   {"config": {...},
//    "table": [{"mode", "played", "won", "drawn", "lost", "goals_for", "goals_against",
//               "goal_difference": {"total": n, "mean": m, "ci95": h}, "points": p}, ...],
//    "pairs": [{"a": A, "b": B, "summary": duel.json's summary, "matches": [duel.json's
//               match objects]}, ...]}
//   pairs in the order (modes[i], modes[j]), i < j.
// league.md: the table, then the matrix of mean goal difference per match (row minus column,
//   ± ci95).
// league.svg: the same matrix as coloured cells (blue: the row mode wins, red: it loses; a
//   cell whose CI excludes 0 is drawn with a thick border), the mean and ci95 written in it.
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tacit/soccer/duel.hpp"

namespace tacit::soccer {

struct LeaguePair {
  std::string a, b;
  std::vector<DuelResult> results;
  DuelSummary summary;
};

struct LeagueRow {
  std::string mode;
  int played = 0, won = 0, drawn = 0, lost = 0;
  int goals_for = 0, goals_against = 0;
  MeanCi goal_difference;  ///< per match
  int points = 0;
};

/// The table (file comment). Throws std::invalid_argument if a pair names a mode not in
/// `modes`.
std::vector<LeagueRow> league_table(std::span<const std::string> modes,
                                    std::span<const LeaguePair> pairs);

nlohmann::ordered_json league_json(const nlohmann::json& config, std::span<const LeagueRow> table,
                                   std::span<const LeaguePair> pairs, int budget);
std::string league_markdown(std::span<const std::string> modes, std::span<const LeagueRow> table,
                            std::span<const LeaguePair> pairs, const std::string& title);
/// Throws std::invalid_argument if `modes` has fewer than two entries.
std::string league_svg(std::span<const std::string> modes, std::span<const LeaguePair> pairs,
                       const std::string& title);

}  // namespace tacit::soccer

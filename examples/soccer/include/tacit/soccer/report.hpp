#pragma once
// Result files of an experiment (a series of matches per coordination mode):
//  - results.json, schema
//      {"config": {...},
//       "modes": {"<mode>": {"matches": K,
//                            "roles": {"<role>": {"overlap_s_per_min": mean, "ci95": half}},
//                            "overlap_total_s_per_min": x,
//                            "packets_per_team": {"mean": m, "max": M},
//                            "agreement": f, "nearest_is_striker": s,
//                            "strikers_not_one": z, "striker_split": x,
//                            "split_windows": w, "team_silence": q,
//                            "inputs": null | {"differ": d, "split_given_differ": p},
//                            "goals_for": g, "goals_against": a,
//                            "shots_for": sf, "shots_against": sa,
//                            "shots_against_outcomes": {"goal": g, "stopped_by": {"<role>": x,
//                                ..., "no_role": x}, "played_by_opponent": p, "out": o,
//                                "rolled_dead": d, "interrupted": i}}}}
//    role keys are tacit::to_string(Role) (striker, defender1, jolly, defender2, libero,
//    supporter, goalie); means are over the K matches; goals_for / goals_against and shots_for /
//    shots_against (kicks on target, MatchResult) and the shots' outcomes (shot_outcomes.hpp) are
//    means per match; agreement, nearest_is_striker, strikers_not_one, striker_split,
//    team_silence and the inputs fractions are the means of the per-match fractions
//    (metrics.hpp); split_windows is the fraction of all the matches' 10 s windows of play whose
//    agreement is below 0.9 (metrics.hpp); "inputs" is null for modes whose agents report no
//    inputs digest (all but tacit). ci95 is the half-width of the 95 % confidence interval of the mean with Student's
//    t: t(0.975, K-1) * s / sqrt(K), s the sample standard deviation; 0 for K = 1.
//  - results.md: one row per role, one column per mode ("mean ± ci95"), then the totals.
//  - overlap.svg: grouped bar chart like the paper's figure: roles on x, overlap seconds per
//    minute on y, one bar per mode with its ci95 error bar, axes, ticks and legend.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tacit/core/roles.hpp"
#include "tacit/soccer/match.hpp"

namespace tacit::soccer {

struct MeanCi {
  double mean = 0.0;
  double ci95 = 0.0;  ///< half-width
};

/// Mean and Student-t 95 % half-width of `values`. Empty: {0, 0}; one value: {v, 0}.
/// Non-finite values throw std::invalid_argument.
MeanCi mean_ci95(std::span<const double> values);

/// ShotOutcomes as means per match.
struct ShotOutcomeMeans {
  double goal = 0.0;
  std::array<double, kRoleCount + 1> stopped_by{};  ///< index Role value; kRoleCount = no role
  double played_by_opponent = 0.0;
  double out = 0.0;
  double rolled_dead = 0.0;
  double interrupted = 0.0;
};

struct ModeSummary {
  std::string mode;
  int matches = 0;
  std::array<MeanCi, kRoleCount> overlap{};  ///< index = tacit::Role value
  MeanCi overlap_total;
  double packets_mean = 0.0;
  std::uint64_t packets_max = 0;
  double agreement = 0.0;
  double nearest_is_striker = 0.0;  ///< mean of the per-match fractions (metrics.hpp)
  double strikers_not_one = 0.0;    ///< mean of the per-match fractions
  double striker_split = 0.0;       ///< mean of the per-match fractions
  double split_windows = 0.0;       ///< split windows / windows over all matches (metrics.hpp)
  double team_silence = 0.0;        ///< mean of the per-match fractions (metrics.hpp)
  bool has_inputs = false;          ///< the agents reported inputs digests
  double inputs_differ = 0.0;       ///< mean of the per-match fractions
  double split_given_differ = 0.0;  ///< mean of the per-match fractions
  double goals_for = 0.0;           ///< mean per match
  double goals_against = 0.0;       ///< mean per match
  double shots_for = 0.0;           ///< mean per match (MatchResult::shots_for)
  double shots_against = 0.0;       ///< mean per match
  ShotOutcomeMeans shot_outcomes;   ///< what became of the shots against (shot_outcomes.hpp)
};

/// Aggregates the matches of one mode. Throws std::invalid_argument if `results` is empty.
ModeSummary summarize(const std::string& mode, std::span<const MatchResult> results);

/// Roles in report order: the six field roles in priority order, then the goalie.
const std::array<Role, kRoleCount>& report_roles();

/// The results.json document (schema in the file comment). Keys keep the order of the schema
/// and modes the given order (ordered_json). Throws std::invalid_argument if two summaries have
/// the same mode name.
nlohmann::ordered_json results_json(const nlohmann::json& config,
                                    std::span<const ModeSummary> modes);

/// The results.md document.
std::string results_markdown(std::span<const ModeSummary> modes, const std::string& title);

/// The overlap.svg document. Throws std::invalid_argument if `modes` is empty.
std::string overlap_svg(std::span<const ModeSummary> modes, const std::string& title);

/// Writes `text` to `path` (truncating). Throws std::runtime_error naming the path on failure.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace tacit::soccer

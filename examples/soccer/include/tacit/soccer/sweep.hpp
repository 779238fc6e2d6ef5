#pragma once
// The loss sweep (tacit-sim sweep): the experiment of report.hpp repeated at several loss levels
// of the team channel, through the same netem shaper the matches use (ShaperProfile's
// impairments.loss, receiver side: each robot loses each teammate's packet on its own).
//
// Loss levels (--loss): comma-separated percentages in [0, 100], e.g. "0,20,40,60,80,95"; each
// is a mean loss rate. Without --burst a level L is Bernoulli loss with probability L / 100.
// With --burst the loss is Gilbert-Elliott (netem "loss gemodel p r 1-h 1-k"):
//   --burst "r=R[,bad=B][,good=G]"   R = P(bad -> good) per packet in (0, 1] (mean burst length
//                                    1 / R packets), B = P(loss | bad) (default 1), G = P(loss |
//                                    good) (default 0), G < B.
// and for every level L the shaper gets p = P(good -> bad) = pi_B R / (1 - pi_B) with
// pi_B = (L/100 - G) / (B - G), so that the stationary loss rate is exactly L. A level outside
// [G, B] (or one needing p > 1) is refused with a message naming it.
//
// sweep.json (ordered keys):
//   {"config": {... as results.json's config, plus "loss_percent": [..],
//               "burst": null | {"r": R, "loss_bad": B, "loss_good": G}},
//    "points": [{"loss_percent": L,
//                "loss": {"model": "bernoulli", "probability": p}
//                      | {"model": "gilbert_elliott", "p": p, "r": r, "one_minus_h": B,
//                         "one_minus_k": G},
//                "modes": {"<mode>": {"matches": K,
//                                     "roles": {"<role>": {"overlap_s_per_min": m, "ci95": h}},
//                                     "overlap_total_s_per_min": {"mean": m, "ci95": h},
//                                     "agreement": {"mean": m, "ci95": h},
//                                     "packets_per_team": {"mean": m, "max": M},
//                                     "budget": N | null (unlimited mode),
//                                     "packets_delivered_per_match": d,
//                                     "goals_for": g, "goals_against": a}}}, ...]}
//   points in the order of --loss, modes in the order of --modes; role keys and ci95 as in
//   results.json (Student t over the K matches).
// sweep.svg: two panels, x = loss %, y = striker overlap (s per minute of play), resp. agreement;
// one line per mode with 95 % CI bars.
// sweep.md: the tables of docs/results.md's loss sweep, one row per level, one column per mode:
// striker overlap, total overlap, agreement (mean ± ci95), packets per team (mean / max and
// delivered per match), goals against per match.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tacit/netem/profile.hpp"
#include "tacit/soccer/report.hpp"

namespace tacit::soccer {

/// Gilbert-Elliott burst shape of the sweep (see the file comment).
struct BurstSpec {
  double r = 1.0;          ///< P(bad -> good) per packet, (0, 1]
  double loss_bad = 1.0;   ///< 1 - h, P(loss | bad), [0, 1]
  double loss_good = 0.0;  ///< 1 - k, P(loss | good), [0, 1], < loss_bad
};

/// "0,20,40" -> {0, 20, 40}. Throws std::invalid_argument (message names the bad item) on an
/// empty list or item, a non-number, a value outside [0, 100] or a repeated value.
std::vector<double> parse_loss_list(const std::string& text);

/// "r=0.3,bad=1,good=0" -> BurstSpec. Keys r (required), bad, good, in any order, each once.
/// Throws std::invalid_argument naming the key or item on anything else.
BurstSpec parse_burst(const std::string& text);

/// The shaper's loss for level `percent` (Bernoulli, or Gilbert-Elliott with p solved so that
/// the stationary loss is `percent`; see the file comment). Throws std::invalid_argument if the
/// level is out of range or not reachable with `burst`.
LossParams loss_for_level(double percent, const std::optional<BurstSpec>& burst);

/// One (loss level, mode) cell of the sweep.
struct SweepCell {
  ModeSummary summary;
  MeanCi agreement;
  double packets_delivered_mean = 0.0;
  bool budgeted = true;  ///< false for modes without a budget (perfect)
};

struct SweepPoint {
  double loss_percent = 0.0;
  LossParams loss;
  std::vector<SweepCell> cells;  ///< one per mode, in mode order
};

/// Aggregates the matches of one cell. Throws std::invalid_argument if `results` is empty and
/// std::logic_error if a budgeted match used more than `budget` packets (must never happen).
SweepCell summarize_cell(const std::string& mode, std::span<const MatchResult> results,
                         bool budgeted, int budget);

/// sweep.json (schema above). Throws std::invalid_argument on an empty sweep or points whose
/// modes differ.
nlohmann::ordered_json sweep_json(const nlohmann::json& config, std::span<const SweepPoint> points,
                                  int budget);

/// sweep.svg. Throws std::invalid_argument on an empty sweep.
std::string sweep_svg(std::span<const SweepPoint> points, const std::string& title);

/// sweep.md (file comment). Throws std::invalid_argument on an empty sweep.
std::string sweep_markdown(std::span<const SweepPoint> points, const std::string& title);

}  // namespace tacit::soccer

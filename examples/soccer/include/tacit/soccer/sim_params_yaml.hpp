#pragma once
// SimParams from YAML (tacit-sim --params FILE) and the defaults written out as YAML
// (tacit-sim params --defaults). The file mirrors SimParams: top-level scalars (own_players,
// opponent_players, tick_hz, substeps, cognition_hz) and one mapping per group (field, ball,
// walk, kick, fall, penalty, game, perception, opponents, behaviour, skills) with the struct's
// field names; every key is optional (a missing key keeps the default). Strict, like tacitd's
// config: an unknown or duplicate key, a wrong type or a value SimParams::validate() refuses is
// a SimParamsError "FILE:LINE:COLUMN: key: reason".
#include <stdexcept>
#include <string>

#include "tacit/soccer/sim_params.hpp"

namespace tacit::soccer {

class SimParamsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses `text` (origin names it in messages) over the defaults. Throws SimParamsError.
SimParams parse_sim_params(const std::string& text, const std::string& origin);
/// Reads and parses `path`. Throws SimParamsError (also for a file that cannot be read).
SimParams load_sim_params(const std::string& path);
/// `params` as a YAML document that parse_sim_params reads back to the same values (every
/// field, numbers in their shortest exact form).
std::string sim_params_yaml(const SimParams& params);

}  // namespace tacit::soccer

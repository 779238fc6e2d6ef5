#include "tacit/cli/solve.hpp"

#include <string>

#include "tacit/cli/json_input.hpp"

namespace tacit::cli {

nlohmann::ordered_json solve(std::string_view command, const nlohmann::json& input) {
  if (command == "assign") return solve_assign(input);
  if (command == "dbscan") return solve_dbscan(input);
  if (command == "voronoi") return solve_voronoi(input);
  if (command == "elvd") return solve_elvd(input);
  if (command == "codec") return solve_codec(input);
  std::string known;
  for (std::string_view c : kSolveCommands) known += (known.empty() ? "" : ", ") + std::string(c);
  throw InputError("unknown command '" + std::string(command) + "' (expected one of: " + known +
                   ")");
}

}  // namespace tacit::cli

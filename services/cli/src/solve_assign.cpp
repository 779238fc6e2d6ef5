// tacit solve assign: Φ on a utility matrix given as JSON.
#include <string>
#include <vector>

#include "tacit/cli/json_input.hpp"
#include "tacit/cli/solve.hpp"
#include "tacit/core/assignment.hpp"

namespace tacit::cli {

nlohmann::ordered_json solve_assign(const nlohmann::json& input) {
  ObjectReader r(input, "input");
  const std::string upath = r.path_of("utility");
  const nlohmann::json& u = as_array(r.required("utility"), upath);
  std::vector<std::vector<double>> rows;
  rows.reserve(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const std::string rpath = upath + "[" + std::to_string(i) + "]";
    const nlohmann::json& row = as_array(u[i], rpath);
    if (i > 0 && row.size() != rows.front().size()) {
      throw InputError(rpath + ": has " + std::to_string(row.size()) + " entries, row 0 has " +
                       std::to_string(rows.front().size()));
    }
    std::vector<double>& out = rows.emplace_back();
    for (std::size_t j = 0; j < row.size(); ++j) {
      out.push_back(as_number(row[j], rpath + "[" + std::to_string(j) + "]"));
    }
  }
  std::string method = "greedy";
  if (const nlohmann::json* m = r.optional("method")) method = as_string(*m, r.path_of("method"));
  if (method != "greedy" && method != "hungarian") {
    throw InputError(r.path_of("method") + ": expected \"greedy\" or \"hungarian\", got \"" +
                     method + "\"");
  }
  r.finish();

  // make_utility_matrix rejects negative entries (std::invalid_argument → exit 2).
  const UtilityMatrix m = make_utility_matrix(rows);
  const Assignment a = method == "greedy" ? assign_priority_greedy(m) : assign_optimal(m);
  nlohmann::ordered_json out;
  out["assignment"] = a.task_of_agent;
  out["total"] = a.total;
  return out;
}

}  // namespace tacit::cli

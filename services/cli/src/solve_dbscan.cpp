// tacit solve dbscan: the clustering step of the merge function f.
#include "tacit/cli/json_input.hpp"
#include "tacit/cli/solve.hpp"
#include "tacit/core/dbscan.hpp"

namespace tacit::cli {

nlohmann::ordered_json solve_dbscan(const nlohmann::json& input) {
  ObjectReader r(input, "input");
  const std::vector<Vec2> points = as_points(r.required("points"), r.path_of("points"));
  const double eps = as_number(r.required("eps"), r.path_of("eps"));
  if (eps < 0.0) throw InputError(r.path_of("eps") + ": must be >= 0");
  const auto min_pts = static_cast<std::size_t>(
      as_integer(r.required("min_pts"), r.path_of("min_pts"), 1, 1'000'000'000));
  r.finish();
  nlohmann::ordered_json out;
  out["labels"] = dbscan(points, eps, min_pts);
  return out;
}

}  // namespace tacit::cli

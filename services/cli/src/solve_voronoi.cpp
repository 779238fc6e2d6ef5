// tacit solve voronoi: the point Voronoi diagram (position generator V).
#include "tacit/cli/json_input.hpp"
#include "tacit/cli/solve.hpp"
#include "tacit/core/point_voronoi.hpp"

namespace tacit::cli {

nlohmann::ordered_json solve_voronoi(const nlohmann::json& input) {
  ObjectReader r(input, "input");
  const std::vector<Vec2> sites = as_points(r.required("sites"), r.path_of("sites"));
  const Bounds bounds = as_bounds(r.required("bounds"), r.path_of("bounds"));
  r.finish();
  // point_voronoi throws std::invalid_argument for coordinates beyond its range (→ exit 2).
  const PointVoronoi v = point_voronoi(sites, bounds);
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const auto& e : v.edges) edges.push_back({e[0], e[1]});
  nlohmann::ordered_json out;
  out["nodes"] = to_json(v.nodes);
  out["edges"] = std::move(edges);
  out["boundary_nodes"] = to_json(v.boundary_nodes);
  return out;
}

}  // namespace tacit::cli

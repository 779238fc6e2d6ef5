// tacit solve elvd: the Elliptical Line Voronoi Diagram of asymmetric obstacles (V with ELVD).
#include <string>

#include "tacit/cli/json_input.hpp"
#include "tacit/cli/solve.hpp"
#include "tacit/core/elvd.hpp"

namespace tacit::cli {

nlohmann::ordered_json solve_elvd(const nlohmann::json& input) {
  ObjectReader r(input, "input");
  const std::string spath = r.path_of("sites");
  const nlohmann::json& a = as_array(r.required("sites"), spath);
  std::vector<AsymmetricSite> sites;
  sites.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ObjectReader s(a[i], spath + "[" + std::to_string(i) + "]");
    AsymmetricSite site;
    site.at = as_vec2(s.required("at"), s.path_of("at"));
    site.dir = as_vec2(s.required("dir"), s.path_of("dir"));
    site.f = as_number(s.required("f"), s.path_of("f"));
    if (site.f < 0.0) throw InputError(s.path_of("f") + ": must be >= 0");
    s.finish();
    sites.push_back(site);
  }
  const Bounds bounds = as_bounds(r.required("bounds"), r.path_of("bounds"));
  r.finish();
  const Elvd v = elliptical_line_voronoi(sites, bounds);
  nlohmann::ordered_json out;
  out["nodes"] = to_json(v.nodes);
  out["boundary_nodes"] = to_json(v.boundary_nodes);
  out["complete"] = v.complete;
  return out;
}

}  // namespace tacit::cli

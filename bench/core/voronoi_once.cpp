#include "voronoi_once.hpp"

#include <stdexcept>

#include "core_scene.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/core/point_voronoi.hpp"

namespace tacit::bench {

VoronoiOnceResult run_voronoi_once(const VoronoiOnceOptions& options) {
  if (options.size < 2) throw std::invalid_argument("voronoi-once: --size must be >= 2");
  if (options.repeat < 1) throw std::invalid_argument("voronoi-once: --repeat must be >= 1");
  ElvdOptions elvd_options;
  if (options.mode == "seeds") {
    elvd_options.mode = ElvdMode::seeds;
  } else if (options.mode == "traced") {
    elvd_options.mode = ElvdMode::traced;
  } else if (options.mode == "certified") {
    elvd_options.mode = ElvdMode::certified;
  } else {
    throw std::invalid_argument("voronoi-once: --mode must be seeds, traced or certified");
  }
  const Scene scene =
      make_scene(options.size, options.size, options.seed + static_cast<unsigned>(options.size));
  std::vector<AsymmetricSite> elvd_sites;
  std::vector<Vec2> pvd_sites;
  for (const Opponent& o : scene.opponents) {
    elvd_sites.push_back({o.position, Vec2::from_polar(1.0, o.heading), 1.0});  // f as the bench
    pvd_sites.push_back(o.position);
  }
  const Bounds bounds = Bounds::of_field(scene.field);
  VoronoiOnceResult r;
  for (int i = 0; i < options.repeat; ++i) {
    r.pvd_nodes = point_voronoi(pvd_sites, bounds).nodes.size();
  }
  Elvd elvd;
  for (int i = 0; i < options.repeat; ++i) {
    elvd = elliptical_line_voronoi(elvd_sites, bounds, elvd_options);
  }
  r.elvd_nodes = elvd.nodes;
  r.elvd_boundary_nodes = elvd.boundary_nodes;
  r.elvd_complete = elvd.complete;
  return r;
}

}  // namespace tacit::bench

#pragma once
// `tacit-bench voronoi-once`: V once on one `tacit-bench core` scene — the point Voronoi diagram
// and one ELVD mode of the scene's opponents — for instruction counts under callgrind (toggle
// collection on `tacit::point_voronoi*` and `tacit::elliptical_line_voronoi*`) and for comparing
// node sets between builds (`--nodes`). docs/geometry.md, "What is measured, by which command".
#include <cstdint>
#include <string>
#include <vector>

#include "tacit/core/vec2.hpp"

namespace tacit::bench {

struct VoronoiOnceOptions {
  int size = 100;                  ///< opponents (= agents) of the scene, >= 2
  std::uint64_t seed = 1;          ///< as `tacit-bench core --seed`: the scene is seed + size
  std::string mode = "certified";  ///< ELVD mode: "seeds", "traced" or "certified"
  int repeat = 1;                  ///< runs of each diagram (> 1 for `perf record`), >= 1
};

struct VoronoiOnceResult {
  std::size_t pvd_nodes = 0;
  std::vector<Vec2> elvd_nodes;           ///< sorted by (x, y), as the ELVD returns them
  std::vector<Vec2> elvd_boundary_nodes;  ///< sorted by (x, y)
  bool elvd_complete = true;
};

/// Builds the scene `tacit-bench core --seed seed` uses for `size` (make_scene(size, size,
/// seed + size)), its opponents as sites (f = 1 m along the heading, as the bench), and runs
/// point_voronoi and elliptical_line_voronoi `repeat` times each (the result is the last run's).
/// Throws std::invalid_argument for a size below 2, a repeat below 1 or an unknown mode.
VoronoiOnceResult run_voronoi_once(const VoronoiOnceOptions& options);

}  // namespace tacit::bench

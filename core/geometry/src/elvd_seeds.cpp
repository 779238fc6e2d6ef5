// ELVD step 2: nodes from the Delaunay triangles of the sites' generator points, solved by Newton
// and validated (docs/geometry.md "ELVD").
#include "elvd_builder.hpp"

#include <boost/polygon/voronoi.hpp>

#include "tacit/core/point_voronoi.hpp"

namespace tacit::elvd_detail {

// ------------------------------------------------------------------------------------------------
// Nodes: validation and merge of Newton's solutions (TripleSolver).

std::size_t Builder::intruder(Vec2 p, const Triple& t) {
  const double d0 = d(t[0], p), d1 = d(t[1], p), d2 = d(t[2], p);
  const double dt = (d0 + d1 + d2) / 3.0;
  // Every site within the tie tolerance of dt is kept for add_node(), which then needs no second
  // proximity query (the tie list of a node is {l : d(l, p) <= dist + kTieList}, dist = d0, and
  // |d0 - dt| < 1e-9 for a solved triple, so dt + 2 kTieList covers it).
  close_.clear();
  close_.push_back({t[0], d0});
  close_.push_back({t[1], d1});
  close_.push_back({t[2], d2});
  const double keep = dt + 2.0 * kTieList;
  close_keep_ = keep;
  std::size_t worst = kNone;
  double worst_d = dt - kTie;
  // Sites with d(p, l) >= 2 |p - M_l| - |F F'|_l > keep (dropped by the tight query) are neither
  // kept nor an intruder (worst_d < keep).
  s_.grid().for_within_tight(p, keep, [&](std::size_t l) {
    if (l == t[0] || l == t[1] || l == t[2]) return;
    const double dl = d(l, p);
    if (dl <= keep) close_.push_back({l, dl});
    if (dl < worst_d || (dl == worst_d && worst != kNone && l < worst)) {
      worst_d = dl;
      worst = l;
    }
  });
  return worst;
}

std::size_t Builder::find_node_within_merge(Vec2 p) const {
  if (nodes_.size() <= kNodeHashMin) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (len(nodes_[i].p - p) <= opt_.merge_distance) return i;
    }
    return kNone;
  }
  // Every node within merge_distance of p lies in a cell that the query square meets. The lowest
  // index wins (as the scan above would find), whatever the order of the visits.
  std::size_t best = kNone;
  node_hash_.for_near(p, opt_.merge_distance * (1.0 + 1e-9), [&](std::size_t i) {
    if (i < best && len(nodes_[i].p - p) <= opt_.merge_distance) best = i;
  });
  return best;
}

std::size_t Builder::add_node_after_intruder(Vec2 p, double dist) {
  if (const std::size_t i = find_node_within_merge(p); i != kNone) {
    // Merged into node i: add_node()'s merge adds the sites l with |d(l, p) - dist| <= kTieList,
    // found by a grid query that evaluates every site of the cells around p. intruder() has just
    // evaluated d(l, p) (the same function, so the same values) for every site with
    // d(l, p) <= close_keep_ (a superset of that grid query's hits, pruned only where
    // d(l, p) > close_keep_), so when dist + kTieList <= close_keep_ the sites are those of
    // close_, and the sorted tie list comes out the same. (Always true for a solved triple:
    // |dist - dt| < 1e-9 against kTieList = 1e-6; the grid query stays as the fallback.)
    if (dist + kTieList <= close_keep_) {
      Node& n = nodes_[i];
      for (const CloseSite& c : close_) {
        if (std::abs(c.d - dist) <= kTieList &&
            !std::binary_search(n.tie.begin(), n.tie.end(), c.l)) {
          n.tie.insert(std::upper_bound(n.tie.begin(), n.tie.end(), c.l), c.l);
        }
      }
      return i;
    }
    return add_node(p, dist);
  }
  Node n;
  n.p = p;
  n.d = dist;
  n.tie.reserve(close_.size());  // one allocation (most nodes have three sites)
  for (const CloseSite& c : close_) {
    if (c.d <= dist + kTieList) n.tie.push_back(c.l);
  }
  return push_node(std::move(n));
}

std::size_t Builder::push_node(Node n) {
  small_stable_sort(n.tie.begin(), n.tie.end(), std::less<>{});
  nodes_.push_back(std::move(n));
  node_ends_.emplace_back();
  ends_made_.push_back(0);
  if (nodes_.size() == kNodeHashMin + 1) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) node_hash_.insert(i, nodes_[i].p);  // starts
  } else if (nodes_.size() > kNodeHashMin + 1) {
    node_hash_.insert(nodes_.size() - 1, nodes_.back().p);
  }
  return nodes_.size() - 1;
}

std::size_t Builder::add_node(Vec2 p, double dist) {
  const double tol = kTieList;
  if (const std::size_t i = find_node_within_merge(p); i != kNone) {
    // Same node found again (e.g. from another triple of a >= 4-site node), or another node
    // within merge_distance: merge site lists. The sites tied at p are those within tol of p's
    // own distance `dist` (n.d is the other point's; two nodes 0.1 mm apart differ by up to
    // 2e-4 m in distance, so testing against n.d dropped the new node's sites).
    Node& n = nodes_[i];
    s_.grid().for_within(p, dist + tol, [&](std::size_t l) {
      if (std::abs(d(l, p) - dist) <= tol && !std::binary_search(n.tie.begin(), n.tie.end(), l)) {
        n.tie.insert(std::upper_bound(n.tie.begin(), n.tie.end(), l), l);
      }
    });
    return i;
  }
  Node n;
  n.p = p;
  n.d = dist;
  s_.grid().for_within(p, dist + tol, [&](std::size_t l) {
    const double dl = d(l, p);
    if (dl <= dist + tol) n.tie.push_back(l);
  });
  return push_node(std::move(n));
}

void Builder::try_triple(Triple t, Vec2 seed, int depth) {
  std::sort(t.begin(), t.end());
  if (t[0] == t[1] || t[1] == t[2]) return;
  // Only a solution near its seed is a local repair of the seed diagram: one farther from the
  // seed than the triple's own extent (the farthest segment midpoint plus the longest segment)
  // belongs to another part of the diagram, where its own seeds find it; following it sends the
  // flips below wandering across the whole diagram.
  auto solve_near = [&](Vec2 from) {
    double reach = 0.0, sep = 0.0;
    for (std::size_t i : t) {
      reach = std::max(reach, len(from - s_[i].mid));
      sep = std::max(sep, s_[i].sep);
    }
    return solve_triple(t, from, reach + sep);
  };
  const std::uint64_t key =
      (static_cast<std::uint64_t>(t[0]) << 42) | (static_cast<std::uint64_t>(t[1]) << 21) | t[2];
  if (depth > 0 && certificate_completes_seeds() &&
      triples_[key].newest != TripleTable::kNoSolution) {
    // A flip to a triple solved before (from its own Delaunay seed or another flip): solved
    // again, it nearly always ends at a solution seen already (302 of the 552 flips at 100+100
    // seed 9 of tacit-bench core did). The rare second solution near this seed is left to the
    // certificate (its marches and parity count); the seeds alone and the traced diagram keep
    // every flip.
    return;
  }
  std::optional<Vec2> p = solve_near(seed);
  if (!p) {
    // Second chance from the centroid of the three segment midpoints. That solve depends on the
    // triple alone, so it is done once per triple: a repeat would fail again or end at the
    // solution it found before, which is then a (triple, solution) seen already (below). Not
    // when the certificate completes the seeds: without the retry the stress scenes of
    // test_elvd_certified miss no more traced nodes than with it (the same count either way).
    TripleTable::Entry& entry = triples_[key];
    if (entry.centroid_tried || certificate_completes_seeds()) return;
    entry.centroid_tried = true;
    Vec2 c{};
    for (std::size_t i : t) c += (s_[i].a + s_[i].b) * 0.5;
    p = solve_near(c / 3.0);
    if (!p) return;
  }
  // A triple can have several equidistant points (e.g. a site whose region is squeezed between
  // two others has two nodes with them), so it is solved from every seed; a (triple, solution)
  // seen before is not processed again, which also ends flip cycles.
  TripleTable::Entry& entry = triples_[key];
  for (std::size_t k = entry.newest; k != TripleTable::kNoSolution; k = solutions_[k].next) {
    if (len(solutions_[k].p - *p) < 1e-6) return;
  }
  solutions_.push_back({*p, entry.newest});
  entry.newest = solutions_.size() - 1;
  const std::size_t bad = intruder(*p, t);
  if (bad == kNone) {
    if (b_.strictly_contains(*p)) add_node_after_intruder(*p, d(t[0], *p));
    return;
  }
  // The triple's equidistant point is inside another site's region: the diagram is locally
  // different from the seed's ("flip"). Try the triples that include the intruder.
  if (depth >= 6) return;
  try_triple({bad, t[1], t[2]}, *p, depth + 1);
  try_triple({t[0], bad, t[2]}, *p, depth + 1);
  try_triple({t[0], t[1], bad}, *p, depth + 1);
}

void Builder::seed_triples(std::span<const std::size_t> labels, Vec2 seed) {
  const double margin = solver_.seed_margin();
  const Vec2 lo{b_.xmin - margin, b_.ymin - margin};
  const Vec2 hi{b_.xmax + margin, b_.ymax + margin};
  if (seed.x < lo.x || seed.x > hi.x || seed.y < lo.y || seed.y > hi.y) return;
  const std::size_t m = std::min<std::size_t>(labels.size(), 6);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        try_triple({labels[i], labels[j], labels[k]}, seed, 0);
      }
    }
  }
}

void Builder::seed_nodes() {
  // Generators: the midpoint of every site's segment (the point itself for a point site; for a
  // segment longer than kGeneratorSpacing, the midpoints of its pieces of at most that length),
  // labelled with their site: far away, d(P, s) behaves like 2 |P - M| - f. The point Voronoi
  // vertices (Delaunay circumcentres) of the generators that touch >= 3 different sites give
  // seeds and triples for Newton. Seeds need not be complete: tracing (below) walks from every
  // node and boundary node and finds the rest.
  std::vector<Vec2> gen;
  std::vector<std::size_t> label;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    solver_.widen_seed_margin(2.0 + s_[i].sep);
    const int k = s_[i].point ? 0 : static_cast<int>(std::ceil(s_[i].sep / kGeneratorSpacing));
    for (int j = 0; j < std::max(k, 1); ++j) {
      gen.push_back(s_[i].a + (s_[i].b - s_[i].a) * ((j + 0.5) / std::max(k, 1)));
      label.push_back(i);
    }
  }
  if (gen.size() <= kBruteForceDelaunay) {
    // Few generators (a typical match): empty-circumcircle test on all triples is cheaper than
    // building Boost's diagram.
    const std::size_t g = gen.size();
    for (std::size_t i = 0; i < g; ++i) {
      for (std::size_t j = i + 1; j < g; ++j) {
        if (label[j] == label[i]) continue;
        for (std::size_t k = j + 1; k < g; ++k) {
          if (label[k] == label[i] || label[k] == label[j]) continue;
          const Vec2 ab = gen[j] - gen[i], ac = gen[k] - gen[i];
          const double den = 2.0 * ab.cross(ac);
          if (std::abs(den) < 1e-12) continue;
          const double ab2 = ab.squared_norm(), ac2 = ac.squared_norm();
          const Vec2 c =
              gen[i] + Vec2{(ac.y * ab2 - ab.y * ac2) / den, (ab.x * ac2 - ac.x * ab2) / den};
          const double r2 = (c - gen[i]).squared_norm() * (1.0 - 1e-12);
          bool empty = true;
          for (std::size_t l = 0; l < g && empty; ++l) {
            if (l != i && l != j && l != k && (gen[l] - c).squared_norm() < r2) empty = false;
          }
          if (!empty) continue;
          std::size_t ids[3] = {label[i], label[j], label[k]};
          std::sort(ids, ids + 3);
          seed_triples(ids, c);
          if (!budget_left()) {
            complete_ = false;
            return;
          }
        }
      }
    }
    return;
  }

  using IPoint = boost::polygon::point_data<std::int32_t>;
  constexpr double kScale = 1.0 / kPointVoronoiResolution;
  std::vector<std::pair<IPoint, std::size_t>> ig;
  for (std::size_t i = 0; i < gen.size(); ++i) {
    ig.emplace_back(IPoint(static_cast<std::int32_t>(std::llround(gen[i].x * kScale)),
                           static_cast<std::int32_t>(std::llround(gen[i].y * kScale))),
                    label[i]);
  }
  std::sort(ig.begin(), ig.end(), [](const auto& x, const auto& y) {
    if (x.first.x() != y.first.x()) return x.first.x() < y.first.x();
    if (x.first.y() != y.first.y()) return x.first.y() < y.first.y();
    return x.second < y.second;
  });
  std::vector<IPoint> pts;
  std::vector<std::size_t> label_begin;  // labels of pts[k]: ig[label_begin[k] .. [k+1])
  for (std::size_t k = 0; k < ig.size(); ++k) {
    if (pts.empty() || !(pts.back() == ig[k].first)) {
      pts.push_back(ig[k].first);
      label_begin.push_back(k);
    }
  }
  label_begin.push_back(ig.size());
  if (pts.size() < 3) return;

  boost::polygon::voronoi_diagram<double> vd;
  boost::polygon::construct_voronoi(pts.begin(), pts.end(), &vd);
  std::vector<std::size_t> labels;
  for (const auto& v : vd.vertices()) {
    labels.clear();
    const auto* e = v.incident_edge();
    do {
      const std::size_t k = e->cell()->source_index();
      for (std::size_t q = label_begin[k]; q < label_begin[k + 1]; ++q) {
        labels.push_back(ig[q].second);
      }
      e = e->rot_next();
    } while (e != v.incident_edge());
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    if (labels.size() < 3) continue;
    seed_triples(labels, {v.x() / kScale, v.y() / kScale});
    if (!budget_left()) {
      complete_ = false;
      return;
    }
  }
}

}  // namespace tacit::elvd_detail

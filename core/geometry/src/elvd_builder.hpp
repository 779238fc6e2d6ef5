#pragma once
// Internal to core/geometry: the ELVD builder, which runs the steps of docs/geometry.md "ELVD"
// over its parts: the sites and their evaluation budget (elvd_site_set.hpp), the triple solver
// (elvd_triple_solver.hpp), the seeds (elvd_seeds.cpp), the boundary scan
// (elvd_boundary_scan.hpp), the arc tracer (elvd_arc_tracer.hpp) and the completeness
// certificate of ElvdMode::certified (elvd_certificate.hpp); elvd.cpp checks the input and writes
// the output.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

#include "elvd_arc_tracer.hpp"
#include "elvd_node_hash.hpp"
#include "elvd_nodes.hpp"
#include "elvd_site.hpp"
#include "elvd_site_set.hpp"
#include "elvd_tolerances.hpp"
#include "elvd_triple_solver.hpp"
#include "elvd_triple_table.hpp"
#include "geometry_util.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/core/small_stable_sort.hpp"

namespace tacit::elvd_detail {

using geometry_detail::clip_to_bounds;
using geometry_detail::less_xy;

/// Builds one ELVD: the seeds (elvd_seeds.cpp), the boundary scan (BoundaryScan), then, by
/// mode, the tracing of every arc (trace_all, one ArcTracer per arc) or the completeness
/// certificate (Certificate). Owns the diagram under construction (nodes, boundary nodes, arc
/// ends); its public part is what the ArcTracer and the Certificate use.
class Builder {
 public:
  Builder(std::vector<Site> sites, const Bounds& bounds, const ElvdOptions& opt)
      : s_(std::move(sites), opt.max_evaluations), b_(bounds), opt_(opt) {}

  Elvd run(std::span<const AsymmetricSite> input);

  // --- what the ArcTracer uses ----------------------------------------------------------------
  SiteSet& sites() { return s_; }
  const Bounds& bounds() const { return b_; }
  const ElvdOptions& options() const { return opt_; }
  const Node& node(std::size_t i) const { return nodes_[i]; }
  const BNode& bnode(std::size_t i) const { return bnodes_[i]; }
  /// TripleSolver::solve.
  std::optional<Vec2> solve_triple(const Triple& t, Vec2 seed,
                                   double radius = std::numeric_limits<double>::infinity()) {
    return solver_.solve(t, seed, radius);
  }
  /// kNone if p is a valid node of t (no site nearer), else the nearest intruding site.
  std::size_t intruder(Vec2 p, const Triple& t);
  /// Adds (or merges) a validated node whose nearest sites are at distance dist.
  std::size_t add_node(Vec2 p, double dist);
  /// Puts p back on the (a, b) bisector (Newton on d_a - d_b); false if it does not converge.
  bool correct(Vec2& p, std::size_t a, std::size_t b);
  /// The boundary node where the (a, b) arc leaves the bounds between inside and outside: a
  /// known one of the pair nearby, or one added.
  std::size_t arrive_boundary(Vec2 inside, Vec2 outside, std::size_t a, std::size_t b);

  // --- what the Certificate uses as well ------------------------------------------------------
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t bnode_count() const { return bnodes_.size(); }
  /// The arc ends of node i; valid after ensure_ends(i) (trace_all() makes them for every node).
  const std::vector<std::size_t>& node_ends(std::size_t i) const { return node_ends_[i]; }
  const End& end(std::size_t e) const { return ends_[e]; }
  /// Makes the arc ends of node i (probing its branches) if not made yet.
  void ensure_ends(std::size_t node);
  /// add_node() for the point of the last intruder() call that found no intruder: the tie list
  /// comes from the distances intruder() kept (close_).
  std::size_t add_node_after_intruder(Vec2 p, double dist);
  /// The lowest-index node within merge_distance of p, or kNone.
  std::size_t find_node_within_merge(Vec2 p) const;
  /// What correct_across() computed at its result: max(d_a, d_b) and site_grad(a) - site_grad(b).
  struct AcrossResult {
    double dab = 0.0;
    Vec2 grad_diff;
  };
  /// Puts p back on the (a, b) bisector along the unit direction n, moving it at most h. With
  /// `at`, also gives max(d_a, d_b) and site_grad(a) - site_grad(b) at the result (the values
  /// the march would otherwise compute again there); with `dab`, max(d_a, d_b) alone. Newton
  /// starts at p + s0 n (a prediction of where the bisector crosses the line).
  bool correct_across(Vec2& p, Vec2 n, double h, std::size_t a, std::size_t b,
                      AcrossResult* at = nullptr, double* dab = nullptr, double s0 = 0.0);
  /// Traces every arc not traced yet, from every node and boundary node (new nodes included);
  /// with `only`, just the arcs whose pair of sites is in it.
  void trace_all(const std::unordered_set<std::uint64_t>* only = nullptr);
  /// The diagram may miss nodes (Elvd::complete is false).
  void mark_incomplete() { complete_ = false; }

 private:
  // --- evaluation -----------------------------------------------------------------------------
  bool budget_left() const { return s_.budget_left(); }
  /// The certificate completes the seeds afterwards (ElvdMode::certified): try_triple() skips the
  /// flips to triples solved before and the centroid retry.
  bool certificate_completes_seeds() const { return opt_.mode == ElvdMode::certified; }
  double d(std::size_t i, Vec2 p) { return s_.d(i, p); }

  // --- nodes ----------------------------------------------------------------------------------
  std::size_t push_node(Node n);
  void seed_nodes();
  void seed_triples(std::span<const std::size_t> labels, Vec2 seed);
  void try_triple(Triple t, Vec2 seed, int depth);

  // --- tracing --------------------------------------------------------------------------------
  void make_node_ends(std::size_t node);
  void make_bnode_end(std::size_t bnode);
  void mark_arrival(std::size_t node, Pair pair, Vec2 from);

  SiteSet s_;
  Bounds b_;
  ElvdOptions opt_;
  TripleSolver solver_{s_, b_};
  bool complete_ = true;
  std::vector<Node> nodes_;
  std::vector<BNode> bnodes_;
  std::vector<End> ends_;
  std::vector<std::vector<std::size_t>> node_ends_;  // ends of each node
  std::vector<char> ends_made_;                      // ends_made_[i]: node_ends_[i] is filled
  std::size_t ends_made_for_ = 0;    // nodes_[0 .. ends_made_for_) were passed to ensure_ends
  std::size_t bnodes_with_end_ = 0;  // bnodes_[0 .. bnodes_with_end_) have their end
  // Nodes hashed for the merge test (above kNodeHashMin nodes): cells a little over twice
  // merge_distance, so that a query within merge_distance meets at most 2 x 2 cells.
  NodeCellHash node_hash_{2.0 * (1.0 + 1e-6) * opt_.merge_distance};
  struct CloseSite {
    std::size_t l;
    double d;
  };
  std::vector<CloseSite> close_;  // sites near the tie distance at the last intruder() point
  double close_keep_ = 0.0;       // close_ holds every site l with d(l, p) <= close_keep_
  // Per triple: the newest of its solutions in solutions_ (linked by `next`), and whether it was
  // solved from its centroid.
  TripleTable triples_;
  struct Solution {
    Vec2 p;
    std::size_t next;
  };
  std::vector<Solution> solutions_;
  struct Arc {
    Pair pair;
    std::size_t from_node, to_node;
    std::vector<Vec2> points;
  };
  std::vector<Arc> arcs_;
  ArcTracerScratch tracer_scratch_;  // the ArcTracer's buffers, reused from arc to arc
};

}  // namespace tacit::elvd_detail

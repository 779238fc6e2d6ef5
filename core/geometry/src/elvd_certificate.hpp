#pragma once
// Internal to core/geometry: ELVD step 5, the completeness certificate of ElvdMode::certified
// (docs/geometry.md "ELVD"). Every bisector arc has two ends, each a node or a boundary node
// listing its two sites (a closed loop has none; where two site segments cross, the crossing is
// the end of four arcs), so for every pair of sites the ends found must be even in number. A
// missing node (a, b, c) makes the pairs (a, b), (a, c) and (b, c) odd, unless other missing nodes
// make them even again. The certificate counts the ends (PairEnds), repairs the odd pairs by
// marching their arcs from the known ends, probes what parity cannot see (segment crossings, lonely
// sites, near-concurrent crossings), then traces what is still odd. It adds validated nodes only,
// through the Builder.
#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

#include "elvd_builder.hpp"
#include "elvd_pair_ends.hpp"

namespace tacit::elvd_detail {

/// Runs once over one Builder's diagram (seeds and boundary scan done). Not copyable; the
/// Builder must outlive it.
class Certificate {
 public:
  explicit Certificate(Builder& diagram) : g_(diagram), s_(diagram.sites()), b_(diagram.bounds()) {}
  Certificate(const Certificate&) = delete;
  Certificate& operator=(const Certificate&) = delete;

  /// Completes the diagram's nodes until every pair of sites has an even number of arc ends,
  /// or marks it incomplete (Builder::mark_incomplete) when the evaluation budget runs out.
  void run();

 private:
  struct ArcNeighbours {
    std::size_t intruder = kNone;  // the nearest site nearer than a and b, or kNone
    std::size_t m = kNone;         // else the nearest other site, if its gap is below the cap
    double g = 0.0;                // its gap d_m - max(d_a, d_b), or the cap
  };
  /// A march from a crossing X of two site segments (probe_crossings) also stops where it comes
  /// back to X: the arc is then a loop from X to X.
  struct MarchHome {
    Vec2 x;                 // the crossing
    double radius = 0.0;    // no node within it of x
    bool left = false;      // the march has been farther than radius from x
    bool returned = false;  // it came back: a chord passed within radius of x
    Vec2 arrival;           // the direction from x of the ray it came back on (when returned)
  };

  bool budget_left() const { return s_.budget_left(); }
  double d(std::size_t i, Vec2 p) { return s_.d(i, p); }
  /// The pairs of sites with an odd number of arc ends (nodes and boundary nodes listing both),
  /// sorted; fills pair_ends_.
  void odd_pairs(std::vector<std::uint64_t>& odd);
  /// The sites around a point q of the (a, b) bisector that matter to the march (grid query).
  ArcNeighbours arc_neighbours(Vec2 q, std::size_t a, std::size_t b, double cap);
  /// The same with dab = max(d_a, d_b) at q already known.
  ArcNeighbours arc_neighbours(Vec2 q, std::size_t a, std::size_t b, double cap, double dab);
  /// True if some site other than a and b is nearer at q than dab = max(d_a, d_b) (that is,
  /// arc_neighbours(q, a, b, 0, dab).intruder != kNone; stops at the first one).
  bool has_intruder(Vec2 q, std::size_t a, std::size_t b, double dab);
  /// Follows the (a, b) arc from one of its ends with a cheap march and adds the node it ends at.
  void probe_arc(Vec2 start, Vec2 dir, std::size_t a, std::size_t b, double h = 0.02,
                 MarchHome* home = nullptr);
  /// Newton on t from seed, re-solved with an intruder in place of t[2] (up to 3 times); adds the
  /// node if valid. True if a node was added or found.
  bool settle_node(Triple t, Vec2 seed);
  /// More solves of a triple whose three segments cross almost at one point and whose three
  /// pairs are all odd (each triple once per run). True if it added a node.
  bool probe_concurrent_crossings(const std::vector<std::uint64_t>& odd);
  /// Marches the four arcs leaving every crossing of two site segments inside the bounds.
  void probe_crossings();
  /// Marches the region boundary of every site inside the bounds with no node or boundary node.
  void probe_lonely_sites();
  /// True if the (a, b) arc leaving the crossing X along v seems to end at a known node.
  bool arc_reaches_known_node(Vec2 x, Vec2 v, double g0, std::size_t a, std::size_t b,
                              const std::vector<std::size_t>& ends);

  Builder& g_;  // the diagram under construction
  SiteSet& s_;
  const Bounds& b_;
  PairEnds pair_ends_;                 // the arc ends of each pair found by the last odd_pairs()
  std::set<Triple> concurrent_tried_;  // triples probe_concurrent_crossings() solved again
};

}  // namespace tacit::elvd_detail

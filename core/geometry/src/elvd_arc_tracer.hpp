#pragma once
// Internal to core/geometry: ELVD step 4's tracer, one bisector arc from one of its ends to the
// node or boundary node where it ends (docs/geometry.md "ELVD").
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "elvd_nodes.hpp"
#include "elvd_site.hpp"

namespace tacit::elvd_detail {

class Builder;
class SiteSet;

/// Buffers of the tracer, reused from one arc to the next (one arc at a time).
struct ArcTracerScratch {
  /// A site that can limit a step: gap d_l - d_a, its rate of change along the tangent and a
  /// bound of its curvature.
  struct NearSite {
    std::size_t l;
    double gap, rate, curv;
  };
  std::vector<char> start_tie;  // start_tie[l]: site l is tied at the start node
  std::vector<double> ga, gb;   // gaps at two points (chord certifications)
  std::vector<NearSite> near;
};

/// Follows the (a, b) bisector from an End by predictor-corrector steps whose length no other
/// site can enter within (Lipschitz and quadratic bounds of the gaps), until it leaves the
/// bounds (a boundary node, found or added), meets a third site (a node, solved and added), or
/// fails (budget, lost trace). Uses the builder's nodes, boundary nodes and solvers.
class ArcTracer {
 public:
  ArcTracer(Builder& builder, const End& e, ArcTracerScratch& scratch);
  /// Traces the arc; ok is false if it could not be followed to its end.
  ArcResult run();

 private:
  using NearSite = ArcTracerScratch::NearSite;

  /// The sites that can limit a step at q (tangent tq): `near_` with gap < refresh_; returns the
  /// one of smallest gap (gmin_) or kNone.
  std::size_t refresh_near(Vec2 q, Vec2 tq);
  /// Gaps at q into out (for the rare certifications): exact below cap, cap (a lower bound) for
  /// the sites the grid rules out; returns the argmin.
  std::size_t full_gaps(Vec2 q, std::vector<double>& out, double cap);
  /// Finishes the arc at node (a, b, m) solved from q; true on success.
  bool finish_at_node(std::size_t m, Vec2 q);
  /// Distance from q to the nearest focus of a segment site a or b (+inf for two point sites).
  double focus_scale(Vec2 q) const;
  /// The longest step from p_ that no site can enter within (see the definition).
  double step_length() const;
  /// True when the gap of site m_ shrinks and would vanish within two steps.
  bool node_ahead() const;
  /// Tries to end the arc at the node ahead by Newton on the triple, certified along the chord;
  /// true if the arc ended there.
  bool reach_node_ahead();
  /// Samples the chord p_ -> x, puts the samples on the bisector and checks that no site other
  /// than m_ can come nearer than a, b in between; the inner samples go to fill.
  bool certify_chord(Vec2 x, std::vector<Vec2>& fill);
  /// Near a singular point ahead: shortens h to approach it, or jumps across it into (q, tn).
  /// True if it jumped.
  bool cross_singular_point(double& h, Vec2& q, Vec2& tn);
  /// Predictor-corrector step from p_: shorter, then longer steps than h until one continues
  /// the arc smoothly. True with (q, tn) on success; h is the step length tried last.
  bool predictor_corrector(double& h, Vec2& q, Vec2& tn);
  /// A site came nearer within the step of length h to q: bisects to its entry point and ends
  /// the arc at the node there, if it can.
  void finish_at_entry(double h, Vec2 q, std::size_t mq, bool jumped);

  Builder& builder_;
  SiteSet& s_;
  ArcTracerScratch& scratch_;
  const std::size_t a_, b_;
  const bool start_at_node_;
  const Vec2 origin_;
  const std::optional<std::pair<Vec2, Vec2>> singular_;
  ArcResult r_;
  Vec2 p_, t_;  // current point and unit tangent
  // refresh_near(): every site not in near_ has a gap >= near_bound_ (= refresh_ then). Any such
  // site allows steps up to 0.2 x refresh_; refresh_ follows the step length, so steps can grow
  // by at most that factor.
  double refresh_;
  double curv_a_ = 0.0, curv_b_ = 0.0;
  double gmin_ = 0.0;        // gap of the site refresh_near() returned
  double near_bound_ = 0.0;  // every site not in near_ has a gap >= this
  std::size_t m_ = kNone;    // that site
  double kappa_ = 0.0;       // curvature of the arc, estimated from the last step
  std::size_t prev_m_ = kNone;
  double prev_gm_ = 0.0, last_moved_ = 0.0;
  std::size_t last_try_site_ = kNone;
  double last_try_gap_ = 0.0;
};

}  // namespace tacit::elvd_detail

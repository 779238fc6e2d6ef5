// ELVD step 4: tracing the bisector arcs from every node and boundary node (docs/geometry.md
// "ELVD").
#include "elvd_builder.hpp"

namespace tacit::elvd_detail {

// ------------------------------------------------------------------------------------------------
// Tracing.

bool Builder::correct(Vec2& p, std::size_t a, std::size_t b) {
  const Site& A = s_[a];
  const Site& B = s_[b];
  Vec2 ga, gb;
  for (int it = 0; it < 12; ++it) {
    s_.count(2);
    const double g = site_dist_grad(A, p, ga) - site_dist_grad(B, p, gb);
    if (std::abs(g) < kSolveTol) return true;
    const Vec2 gr = ga - gb;
    const double g2 = gr.squared_norm();
    if (!(g2 > 1e-20)) return false;
    p -= gr * (g / g2);
  }
  s_.count(2);
  return std::abs(site_dist(A, p) - site_dist(B, p)) < 1e-9;
}

bool Builder::correct_across(Vec2& p, Vec2 n, double h, std::size_t a, std::size_t b,
                             AcrossResult* at, double* dab, double s0) {
  // 1-D Newton on g(s) = d_a(p + s n) - d_b(p + s n). Unlike correct() it converges fast near a
  // crossing of the two segments too, where grad g vanishes and the bisector is singular.
  // g'(s) = sum over the four foci of +-((q - F) . n) / |q - F| (a point site counts its focus
  // twice); the Newton step g / g' is taken as g L / N over the common denominator L of the four
  // lengths, one division per iteration instead of five (the chain of square root, division and
  // division was the correction's latency).
  const Site& A = s_[a];
  const Site& B = s_[b];
  const Vec2 fa = A.a, fa2 = A.b, fb = B.a, fb2 = B.b;  // a point site has b = a, sep = 0
  double s = s0;
  for (int it = 0; it < 10; ++it) {
    s_.count(2);
    const Vec2 q = p + n * s;
    const Vec2 u0 = q - fa, u1 = q - fa2, u2 = q - fb, u3 = q - fb2;
    const double l0 = len(u0), l1 = len(u1), l2 = len(u2), l3 = len(u3);
    const double da = l0 + l1 - A.sep;
    const double db = l2 + l3 - B.sep;
    const double g = da - db;
    if (std::abs(g) < 1e-7) {  // a march point, not a result: 1e-7 m of distance is plenty
      p = q;
      if (dab != nullptr) *dab = std::max(da, db);
      if (at != nullptr) {
        at->dab = std::max(da, db);
        auto unit = [](Vec2 u, double l) { return l > 0.0 ? Vec2{u.x / l, u.y / l} : Vec2{}; };
        at->grad_diff = (unit(u0, l0) + unit(u1, l1)) - (unit(u2, l2) + unit(u3, l3));
      }
      return true;
    }
    const double c0 = u0.dot(n), c1 = u1.dot(n), c2 = u2.dot(n), c3 = u3.dot(n);
    const double l01 = l0 * l1, l23 = l2 * l3;
    // slope = (c0 / l0 + c1 / l1 - c2 / l2 - c3 / l3) = num / (l01 l23)
    const double num = (c0 * l1 + c1 * l0) * l23 - (c2 * l3 + c3 * l2) * l01;
    const double den = l01 * l23;
    if (!(den > 0.0)) return false;  // at a focus: no Newton step from here
    if (!(std::abs(num) > 1e-12 * den)) return false;
    s -= g * den / num;
    if (!(std::abs(s) <= h)) return false;  // not near the predicted point
  }
  return false;
}

void Builder::make_node_ends(std::size_t ni) {
  const Node n = nodes_[ni];
  // Probe radius: small against the gaps of the sites not tied at the node (so no other site can
  // enter between the node and the probe), and against the distance to other nodes.
  constexpr double kMaxProbe = 0.02;
  double rho = kMaxProbe;
  s_.grid().for_within(n.p, n.d + kMaxProbe * kLipschitz / kStepSafety, [&](std::size_t l) {
    if (std::binary_search(n.tie.begin(), n.tie.end(), l)) return;
    rho = std::min(rho, kStepSafety * (d(l, n.p) - n.d) / kLipschitz);
  });
  for (std::size_t j = 0; j < nodes_.size(); ++j) {
    if (j != ni) rho = std::min(rho, 0.3 * len(nodes_[j].p - n.p));
  }
  rho = std::max(rho, 1e-8);
  for (std::size_t x = 0; x < n.tie.size(); ++x) {
    for (std::size_t y = x + 1; y < n.tie.size(); ++y) {
      const std::size_t a = n.tie[x], b = n.tie[y];
      const Vec2 g = site_grad(s_[a], n.p) - site_grad(s_[b], n.p);
      if (!(g.squared_norm() > 1e-16)) continue;
      const Vec2 t = unit_or_zero(perp(g));
      for (double sign : {1.0, -1.0}) {
        Vec2 q = n.p + t * (sign * rho);
        if (!correct(q, a, b)) continue;
        // The branch exists if a and b are the two nearest sites there.
        const double da = d(a, q);
        bool nearest_pair = true;
        s_.grid().for_within(q, da, [&](std::size_t l) {
          if (nearest_pair && l != a && l != b && d(l, q) <= da) nearest_pair = false;
        });
        if (!nearest_pair || !b_.strictly_contains(q)) continue;
        const Vec2 dir = unit_or_zero(q - n.p);
        bool dup = false;
        for (std::size_t e : node_ends_[ni]) {
          if (ends_[e].pair == Pair{a, b} && ends_[e].dir.dot(dir) > 0.9999) dup = true;
        }
        if (dup) continue;
        node_ends_[ni].push_back(ends_.size());
        ends_.push_back({q, dir, Pair{a, b}, ni, kNone, false, false});
      }
    }
  }
}

void Builder::make_bnode_end(std::size_t bi) {
  const BNode& bn = bnodes_[bi];
  const Vec2 g = site_grad(s_[bn.pair[0]], bn.p) - site_grad(s_[bn.pair[1]], bn.p);
  Vec2 t = unit_or_zero(perp(g));
  if (t.dot(bn.inward) < 0.0) t = -t;
  ends_.push_back({bn.p, t, bn.pair, kNone, bi, false, false});
}

std::size_t Builder::arrive_boundary(Vec2 inside, Vec2 outside, std::size_t a, std::size_t b) {
  // Exit point of the chord, then the exact crossing on that side by bisection.
  const Vec2 dv = outside - inside;
  const auto clip = clip_to_bounds(inside, dv, 0.0, 1.0, b_);
  Vec2 x = clip ? inside + dv * clip->second : inside;
  const Pair pair = ordered(a, b);
  const double h = len(dv);
  std::size_t best = kNone;
  double best_d = std::max(2.0 * h, 1e-3);
  for (std::size_t i = 0; i < bnodes_.size(); ++i) {
    if (bnodes_[i].pair != pair) continue;
    const double dd = len(bnodes_[i].p - x);
    if (dd < best_d) {
      best_d = dd;
      best = i;
    }
  }
  if (best != kNone) return best;
  // The scan did not see this crossing (a region touching the bounds over less than its
  // tolerance): add it. Side and its direction from the exit point.
  Vec2 inward{0, 1}, u{1, 0};
  const double dist_side[4] = {x.y - b_.ymin, b_.xmax - x.x, b_.ymax - x.y, x.x - b_.xmin};
  const int side = static_cast<int>(std::min_element(dist_side, dist_side + 4) - dist_side);
  const Vec2 inw[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
  inward = inw[side];
  u = perp(inward);
  auto clamp = [&](Vec2 p) {
    return Vec2{std::clamp(p.x, b_.xmin, b_.xmax), std::clamp(p.y, b_.ymin, b_.ymax)};
  };
  x = clamp(x);
  Vec2 lo = clamp(x - u * (2.0 * h)), hi = clamp(x + u * (2.0 * h));
  double glo = d(a, lo) - d(b, lo), ghi = d(a, hi) - d(b, hi);
  if ((glo <= 0.0) != (ghi <= 0.0)) {
    for (int k = 0; k < 60; ++k) {
      const Vec2 mid = (lo + hi) * 0.5;
      const double gm = d(a, mid) - d(b, mid);
      if ((gm <= 0.0) == (glo <= 0.0)) {
        lo = mid;
        glo = gm;
      } else {
        hi = mid;
      }
    }
    x = (lo + hi) * 0.5;
  }
  bnodes_.push_back({x, pair, inward});
  return bnodes_.size() - 1;
}

void Builder::mark_arrival(std::size_t ni, Pair pair, Vec2 from) {
  const Vec2 dir = unit_or_zero(from - nodes_[ni].p);
  std::size_t best = kNone;
  double best_dot = -2.0;
  for (std::size_t e : node_ends_[ni]) {
    if ((ends_[e].done && !ends_[e].failed) || ends_[e].pair != pair) continue;
    const double dot = ends_[e].dir.dot(dir);
    if (dot > best_dot) {
      best_dot = dot;
      best = e;
    }
  }
  if (best != kNone) {
    ends_[best].done = true;
    ends_[best].failed = false;  // the arc is known from its other end
  }
}

void Builder::ensure_ends(std::size_t ni) {
  if (ends_made_[ni]) return;
  ends_made_[ni] = 1;
  make_node_ends(ni);
}

void Builder::trace_all(const std::unordered_set<std::uint64_t>* only) {
  auto wanted = [&](Pair p) { return only == nullptr || only->count(pair_key(p)) != 0; };
  while (bnodes_with_end_ < bnodes_.size()) make_bnode_end(bnodes_with_end_++);
  auto make_pending_ends = [&]() {
    while (ends_made_for_ < nodes_.size()) ensure_ends(ends_made_for_++);
  };
  make_pending_ends();
  for (std::size_t ei = 0; ei < ends_.size(); ++ei) {
    if (ends_[ei].done || !wanted(ends_[ei].pair)) continue;
    if (!budget_left()) {
      complete_ = false;
      return;
    }
    ends_[ei].done = true;
    const End e = ends_[ei];
    ArcResult r = ArcTracer(*this, e, tracer_scratch_).run();
    if (!r.ok) {
      ends_[ei].failed = true;  // the arc may still be traced from its other end
      continue;
    }
    if (r.to_node != kNone) {
      make_pending_ends();  // a node discovered by this trace gets its ends first
      const Vec2 from = r.points.size() >= 2 ? r.points[r.points.size() - 2] : e.start;
      mark_arrival(r.to_node, e.pair, from);
    } else if (r.to_bnode != kNone) {
      if (r.to_bnode >= bnodes_with_end_) {
        // A new boundary node found by this trace: its (only) end is this arc.
        while (bnodes_with_end_ < bnodes_.size()) make_bnode_end(bnodes_with_end_++);
      }
      for (auto& other : ends_) {
        if (other.bnode == r.to_bnode) {
          other.done = true;
          other.failed = false;
        }
      }
    }
    const std::size_t from_node = e.node;
    arcs_.push_back({e.pair, from_node, r.to_node, std::move(r.points)});
  }
  for (const End& e : ends_) {
    if (e.failed) complete_ = false;  // an arc that could be followed from neither end
  }
}

}  // namespace tacit::elvd_detail

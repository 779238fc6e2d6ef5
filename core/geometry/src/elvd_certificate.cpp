// ELVD step 5: the completeness certificate of the seeds' nodes (ElvdMode::certified;
// docs/geometry.md "ELVD"), over the diagram the Builder holds.
#include "elvd_certificate.hpp"

#include "elvd_builder.hpp"

namespace tacit::elvd_detail {

void Certificate::odd_pairs(std::vector<std::uint64_t>& odd) {
  pair_ends_.clear();
  for (std::size_t i = 0; i < g_.node_count(); ++i) {
    const std::vector<std::size_t>& tie = g_.node(i).tie;
    if (tie.size() == 3) {
      // A node of three sites: three arcs, one of each pair.
      pair_ends_.add(pair_key({tie[0], tie[1]}), i);
      pair_ends_.add(pair_key({tie[0], tie[2]}), i);
      pair_ends_.add(pair_key({tie[1], tie[2]}), i);
    } else {
      // Four or more sites: only the pairs adjacent around the node have an arc; the branches
      // found by probing (make_node_ends) say which.
      g_.ensure_ends(i);
      for (std::size_t e : g_.node_ends(i)) pair_ends_.add(pair_key(g_.end(e).pair), i);
    }
  }
  for (std::size_t j = 0; j < g_.bnode_count(); ++j) {
    pair_ends_.add(pair_key(g_.bnode(j).pair), kBnodeFlag | j);
  }
  pair_ends_.odd_pairs(s_.size(), odd);
}

Certificate::ArcNeighbours Certificate::arc_neighbours(Vec2 q, std::size_t a, std::size_t b,
                                                       double cap) {
  const double da = d(a, q);
  return arc_neighbours(q, a, b, cap, std::max(da, d(b, q)));
}

Certificate::ArcNeighbours Certificate::arc_neighbours(Vec2 q, std::size_t a, std::size_t b,
                                                       double cap, double dab) {
  ArcNeighbours r;
  r.g = cap;
  const double keep = dab + cap;
  double best = std::numeric_limits<double>::infinity();
  // Sites with d(q, l) >= 2 |q - M_l| - |F F'|_l > keep (dropped by the tight query) are neither
  // nearer than a, b nor within the cap.
  s_.grid().for_within_tight(q, keep, [&](std::size_t l) {
    if (l == a || l == b) return;
    const double dl = d(l, q);
    if (dl < dab) {
      if (dl < best || (dl == best && l < r.intruder)) {
        best = dl;
        r.intruder = l;
      }
    } else if (dl - dab < r.g || (dl - dab == r.g && r.m != kNone && l < r.m)) {
      r.g = dl - dab;
      r.m = l;
    }
  });
  return r;
}

bool Certificate::has_intruder(Vec2 q, std::size_t a, std::size_t b, double dab) {
  // arc_neighbours() with cap 0 visits the same sites; its intruder exists iff one has dl < dab.
  bool found = false;
  s_.grid().for_within_tight(q, dab, [&](std::size_t l) {
    if (found || l == a || l == b) return;
    if (d(l, q) < dab) found = true;
  });
  return found;
}

bool Certificate::settle_node(Triple t, Vec2 seed) {
  for (int k = 0; k < 3; ++k) {
    const auto x = g_.solve_triple(t, seed, 2.0);
    if (!x) return false;
    const std::size_t bad = g_.intruder(*x, t);
    if (bad == kNone) {
      if (!b_.strictly_contains(*x)) return false;
      g_.add_node_after_intruder(*x, d(t[0], *x));
      return true;
    }
    // Another site is nearer there: the (a, b) arc ends at its node instead.
    t[2] = bad;
    seed = *x;
  }
  return false;
}

void Certificate::probe_arc(Vec2 start, Vec2 dir, std::size_t a, std::size_t b, double h,
                            MarchHome* home) {
  // March along the bisector d_a = d_b (tangent step, Newton back onto it) while a and b stay the
  // two nearest sites. With g the gap of the third-nearest site m and r its rate of decrease per
  // metre of arc (from the last step), the step is the larger of g / 4 (g is 4-Lipschitz, so no
  // site can overtake within it) and 0.7 g / r (where the linear trend of g reaches 30 % of it),
  // at least 2 mm, at most twice the last step and 0.5 m. When m's gap would vanish within
  // the next step, Newton on (a, b, m) is tried for the node ahead. Nothing here is a proof: a node
  // it adds is validated (a true node), and the parity count decides what is left to do.
  Vec2 p = start, t = dir;
  std::size_t prev_m = kNone;
  double prev_g = std::numeric_limits<double>::infinity();
  int newton_tries = 0;
  double bend = 0.0;  // curvature of the last accepted step (left turns positive)
  for (int step = 0; step < 80 && budget_left(); ++step) {
    // A step is accepted when it continues the arc smoothly (chord within ~25 deg and new
    // tangent within 45 deg of the current tangent), otherwise halved: the march must not turn
    // back or jump to another branch (near a focus the bisector bends on the focus' scale).
    Vec2 q = p + t * h;
    Vec2 tn;
    Builder::AcrossResult at;  // d and gradients at q from the correction (not evaluated again)
    // Newton starts where the arc would cross the correction line if it kept the curvature of
    // the last step (sin of its turn over its length); it ends at the same crossing.
    const double s0 = std::clamp(0.5 * bend * h * h, -0.5 * h, 0.5 * h);
    bool ok = g_.correct_across(q, perp(t), h, a, b, &at, nullptr, s0);
    if (ok) {
      const double cl = len(q - p);
      tn = unit_or_zero(perp(at.grad_diff));
      if (tn.dot(t) < 0.0) tn = -tn;
      ok = cl > 0.0 && (q - p).dot(t) >= 0.9 * cl && cl <= 2.0 * h && tn.dot(t) >= 0.7;
    }
    if (!ok) {
      h *= 0.5;
      if (h < 1e-5) return;  // cannot follow it cheaply (left to the parity count)
      continue;
    }
    if (!b_.contains(q)) return;  // the arc ends on the boundary (the scan's boundary node)
    if (home != nullptr) {
      // Back at the crossing X it started from (the chord passes within the node-free radius of
      // X after the march had left that disc): the arc is a loop from X to X. It came back along
      // the ray from X towards p, the chord's direction reversed.
      const Vec2 c = q - p;
      const double along = std::clamp((home->x - p).dot(c) / c.squared_norm(), 0.0, 1.0);
      if (home->left && len(p + c * along - home->x) <= home->radius) {
        home->returned = true;
        home->arrival = unit_or_zero(p - q);
        return;
      }
      if (len(q - home->x) > home->radius) home->left = true;
    }
    // The sites nearer than a and b, and the nearest other site m with its gap g, exactly when
    // g < cap (cap >= 8 h, so a capped gap still allows the next step of at most 2 h).
    const double cap = std::max(8.0 * h, 0.1);
    const ArcNeighbours nb = arc_neighbours(q, a, b, cap, at.dab);
    if (nb.intruder != kNone) {
      // A third site came nearer within the step: the arc ends at its node, between p and q.
      settle_node({a, b, nb.intruder}, (p + q) * 0.5);
      return;
    }
    const std::size_t m = nb.m;
    const double g = nb.g;
    const double moved = len(q - p);
    const double rate = m != kNone && m == prev_m && prev_g > g ? (prev_g - g) / moved : 0.0;
    double next = std::max(0.25 * g, rate > 0.0 ? 0.7 * g / rate : 2.0 * h);
    next = std::clamp(std::min(next, 2.0 * h), 2e-3, 0.5);
    if (rate > 0.0 && g < 1.5 * rate * next && newton_tries < 2) {
      // m's gap would vanish within the step: its node is near.
      ++newton_tries;
      const auto x = g_.solve_triple({a, b, m}, q, 2.0 * next + 0.05);
      if (x && (*x - q).dot(t) > 0.0 && b_.strictly_contains(*x)) {
        const Triple tr{a, b, m};
        if (g_.intruder(*x, tr) == kNone) {
          g_.add_node_after_intruder(*x, d(a, *x));
          return;
        }
      }
    }
    prev_m = m;
    prev_g = g;
    bend = t.cross(tn) / moved;
    p = q;
    t = tn;
    h = next;
  }
}

bool Certificate::arc_reaches_known_node(Vec2 x, Vec2 v, double g0, std::size_t a, std::size_t b,
                                         const std::vector<std::size_t>& ends) {
  // The known node N of (a, b) nearest to X roughly ahead along v (within ~45 deg) is accepted as
  // the arc's end when the bisector points at 1/4, 1/2 and 3/4 of the chord X -> N have a and b as
  // their two nearest sites. A heuristic like the march it replaces (a site entering and leaving
  // between two samples is not seen).
  std::size_t best = kNone;
  double best_l = std::numeric_limits<double>::infinity();
  auto at = [&](std::size_t code) {
    return (code & kBnodeFlag) != 0 ? g_.bnode(code & ~kBnodeFlag).p : g_.node(code).p;
  };
  for (const std::size_t code : ends) {
    const Vec2 w = at(code) - x;
    const double l = len(w);
    if (l > 0.0 && w.dot(v) >= 0.7 * l && l < best_l) {
      best_l = l;
      best = code;
    }
  }
  if (best == kNone || !(g0 > 0.0)) return false;  // no candidate, or a third site tied at X
  const Vec2 n = at(best);
  // Newton across starts on the parabola that leaves X along v and reaches N: at a fraction f of
  // the chord it lies l tan(angle(chord, v)) f (1 - f) to the side of v.
  const Vec2 c = unit_or_zero(n - x);
  const double side = best_l * c.cross(v) / c.dot(v);  // c.v >= 0.7: N is within ~45 deg
  for (const double f : {0.25, 0.5, 0.75}) {
    const Vec2 lin = x + (n - x) * f;
    Vec2 q = lin;
    double dab = 0.0;  // max(d_a, d_b) at q, as g_.correct_across() computed it there
    const double s0 = std::clamp(side * f * (1.0 - f), -0.15 * best_l, 0.15 * best_l);
    if (!g_.correct_across(q, perp(c), 0.3 * best_l, a, b, nullptr, &dab, s0) ||
        (q - x).dot(v) <= 0.0) {
      return false;
    }
    if (has_intruder(q, a, b, dab)) return false;
  }
  return true;
}

void Certificate::probe_crossings() {
  // Where two site segments cross, both distances vanish and four arcs of their bisector leave
  // the crossing point X (two branches cross there): X is an end of four arcs that no node lists,
  // and the nodes at their other ends come in pairs of the same triple (a third site c on both
  // sides of the crossing), which the parity count cannot see. Each of the four arcs is marched
  // from X. Near X, d_a ~ alpha_a (n_a . v)^2 (alpha = (1/u + 1/(f - u)) / 2, u and f - u the
  // distances from X to the foci along the segment), so the branches are the lines
  // sqrt(alpha_a) |n_a . v| = sqrt(alpha_b) |n_b . v|.
  std::vector<std::size_t> known;
  for (std::size_t a = 0; a < s_.size(); ++a) {
    const Site& A = s_[a];
    if (A.point) continue;
    s_.grid().for_within(A.mid, A.sep, [&](std::size_t b) {
      if (b <= a || s_[b].point) return;
      const Site& B = s_[b];
      const auto z = common_zero_set(A, B);
      if (!z || len(z->first - z->second) > 0.0) return;  // no crossing, or collinear overlap
      const Vec2 x = z->first;
      if (!b_.strictly_contains(x)) return;
      double focus = std::numeric_limits<double>::infinity();  // distance to the nearest focus
      auto alpha = [&](const Site& S) {
        const double u = len(x - S.a), w = len(x - S.b);
        focus = std::min({focus, u, w});
        return (u > 1e-9 && w > 1e-9) ? 0.5 * (1.0 / u + 1.0 / w) : 0.0;
      };
      const double ka = std::sqrt(alpha(A)), kb = std::sqrt(alpha(B));
      if (!(ka > 0.0 && kb > 0.0)) return;  // crossing at a focus: no simple branch structure
      const Vec2 na = unit_or_zero(perp(A.b - A.a)), nb = unit_or_zero(perp(B.b - B.a));
      // Gap of the third-nearest site at X (d_a = d_b = 0 there): no site can enter the arcs
      // within g0 / 4 of X (4-Lipschitz).
      const ArcNeighbours at_x = arc_neighbours(x, a, b, 0.5);
      const double g0 = at_x.intruder == kNone ? at_x.g : 0.0;  // 0.5 if no site within 0.5
      pair_ends_.ends_of(pair_key({a, b}), known);
      const Vec2 d0 = unit_or_zero(perp(na * ka - nb * kb));
      const Vec2 d1 = unit_or_zero(perp(na * ka + nb * kb));
      const std::array<Vec2, 4> rays{d0, -d0, d1, -d1};
      std::array<bool, 4> done{};  // the ray is the far end of a loop already marched
      // No node within radius of X: g0 / 4 bounds the third site's approach (4-Lipschitz), and
      // well inside the scale of the bends near a focus.
      MarchHome home;
      home.x = x;
      home.radius = std::min(kStepSafety * 0.25 * g0, 0.25 * focus);
      for (std::size_t k = 0; k < rays.size(); ++k) {
        if (done[k]) continue;
        if (!budget_left()) return;
        const Vec2 v = rays[k];
        if (arc_reaches_known_node(x, v, g0, a, b, known)) continue;
        // First step: a quarter of g0 (at least 2 cm), but well inside the scale on which the
        // bisector bends near a focus.
        home.left = home.returned = false;
        probe_arc(x, v, a, b, std::max(1e-4, std::min(std::max(0.25 * g0, 0.02), 0.25 * focus)),
                  &home);
        if (home.returned) {
          // A loop (around a focus, typically): it came back on the ray nearest to its arrival
          // direction, which needs no march of its own.
          std::size_t back = k;
          for (std::size_t j = 0; j < rays.size(); ++j) {
            if (rays[j].dot(home.arrival) > rays[back].dot(home.arrival)) back = j;
          }
          done[back] = true;
        }
      }
    });
  }
}

void Certificate::probe_lonely_sites() {
  // A site whose region lies inside the bounds but has no known node nor boundary node: its
  // region is a lens between two others (the two nodes of one triple, which parity cannot see)
  // or enclosed by one other region (a closed loop, no node). From the segment's midpoint M
  // (d = 0 there) towards the nearest other site's midpoint, the region's boundary is found by
  // bisection; the arc there is marched both ways.
  std::vector<char> has_end(s_.size(), 0);
  for (std::size_t k = 0; k < g_.node_count(); ++k) {
    const Node& n = g_.node(k);
    for (const std::size_t l : n.tie) has_end[l] = 1;
  }
  for (std::size_t k = 0; k < g_.bnode_count(); ++k) {
    const BNode& bn = g_.bnode(k);
    has_end[bn.pair[0]] = has_end[bn.pair[1]] = 1;
  }
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const Site& si = s_[i];
    if (has_end[i] || !b_.strictly_contains(si.mid) || !budget_left()) continue;
    const Top3 at_m = s_.nearest3(si.mid);
    if (at_m.i1 != i) continue;  // M on another site's segment: no region to search from here
    const std::size_t l0 = at_m.i2;
    if (l0 == kNone) continue;
    Vec2 lo = si.mid, hi = s_[l0].mid;
    std::size_t other = l0;
    for (int k = 0; k < 40 && len(hi - lo) > 1e-9; ++k) {
      const Vec2 mid = (lo + hi) * 0.5;
      const Top3 t = s_.nearest3(mid);
      if (t.i1 == i) {
        lo = mid;
      } else {
        hi = mid;
        other = t.i1;
      }
    }
    Vec2 p = (lo + hi) * 0.5;
    if (!g_.correct(p, i, other) || !b_.strictly_contains(p)) continue;
    const Vec2 dir = unit_or_zero(perp(site_grad(si, p) - site_grad(s_[other], p)));
    for (const double sign : {1.0, -1.0}) probe_arc(p, dir * sign, i, other);
  }
}

namespace {
// A triple's three segment crossings within this box size count as "almost at one point".
constexpr double kConcurrentExtent = 0.01;
// Seeds per side of the grid over that box.
constexpr int kConcurrentGrid = 5;
}  // namespace

bool Certificate::probe_concurrent_crossings(const std::vector<std::uint64_t>& odd) {
  // Three site segments crossing almost at one point (within millimetres) give their triple
  // several nodes of near-zero distance a fraction of a millimetre apart, in the small triangle of
  // the three crossings; the seeds' and the marches' solves reach some of them only (50+50 seed 4
  // of tacit-bench: four nodes of one triple within 4 mm, one missed, so parity stayed odd and
  // the whole diagram was traced, which missed it too). A known node's triple whose three pairs
  // are all odd, with its three segments crossing pairwise within kConcurrentExtent, is solved
  // again, once per run, from a grid of seeds over the box of its three crossings. It adds
  // validated nodes only, so what it finds is true whether or not parity is then even.
  std::unordered_set<std::uint64_t> odd_set(odd.begin(), odd.end());
  bool added = false;
  std::vector<std::size_t> ends;
  for (const std::uint64_t key : odd) {
    pair_ends_.ends_of(key, ends);
    for (const std::size_t code : ends) {
      if ((code & kBnodeFlag) != 0 || g_.node(code).tie.size() != 3) continue;
      const Triple t{g_.node(code).tie[0], g_.node(code).tie[1], g_.node(code).tie[2]};
      if (!odd_set.count(pair_key({t[0], t[1]})) || !odd_set.count(pair_key({t[0], t[2]})) ||
          !odd_set.count(pair_key({t[1], t[2]})) || !concurrent_tried_.insert(t).second) {
        continue;
      }
      std::vector<Vec2> corners;
      bool crossing = true;
      for (const auto& [x, y] :
           {std::pair{t[0], t[1]}, std::pair{t[0], t[2]}, std::pair{t[1], t[2]}}) {
        const auto z = common_zero_set(s_[x], s_[y]);
        if (!z || len(z->first - z->second) > 0.0) {
          crossing = false;
          break;
        }
        corners.push_back(z->first);
      }
      if (!crossing) continue;
      Vec2 lo = corners[0], hi = corners[0];
      for (const Vec2 c : corners) {
        lo = {std::min(lo.x, c.x), std::min(lo.y, c.y)};
        hi = {std::max(hi.x, c.x), std::max(hi.y, c.y)};
      }
      const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
      if (!(extent <= kConcurrentExtent)) continue;  // not near-concurrent
      const double pad = 0.25 * extent + 1e-4;
      lo = lo - Vec2{pad, pad};
      hi = hi + Vec2{pad, pad};
      const double radius = 2.0 * len(hi - lo);
      for (int i = 0; i < kConcurrentGrid; ++i) {
        for (int j = 0; j < kConcurrentGrid; ++j) {
          if (!budget_left()) return added;
          const Vec2 seed{lo.x + (hi.x - lo.x) * (i + 0.5) / kConcurrentGrid,
                          lo.y + (hi.y - lo.y) * (j + 0.5) / kConcurrentGrid};
          const auto x = g_.solve_triple(t, seed, radius);
          if (!x || !b_.strictly_contains(*x) || g_.find_node_within_merge(*x) != kNone) continue;
          if (g_.intruder(*x, t) != kNone) continue;
          g_.add_node_after_intruder(*x, d(t[0], *x));
          added = true;
        }
      }
    }
  }
  return added;
}

void Certificate::run() {
  std::vector<std::uint64_t> odd;
  odd_pairs(odd);  // the ends known of each pair, for probe_crossings()
  probe_crossings();
  probe_lonely_sites();
  // 1. Cheap marches from the known ends of every odd pair, while they find nodes.
  std::set<std::pair<std::size_t, std::uint64_t>> probed;  // (end, pair) marched from
  std::vector<std::size_t> ends;
  for (int round = 0; round < 32; ++round) {
    odd_pairs(odd);
    if (odd.empty()) return;
    if (round == 0 && probe_concurrent_crossings(odd)) {  // cheap; before any march
      odd_pairs(odd);
      if (odd.empty()) return;
    }
    const std::size_t before = g_.node_count();
    for (const std::uint64_t key : odd) {
      const std::size_t a = static_cast<std::size_t>(key >> 32);
      const std::size_t b = static_cast<std::size_t>(key & 0xffffffffULL);
      pair_ends_.ends_of(key, ends);
      for (const std::size_t code : ends) {
        const bool bnode = (code & kBnodeFlag) != 0;
        const std::size_t idx = code & ~kBnodeFlag;
        if (!probed.emplace(code, key).second) continue;
        if (!budget_left()) {
          g_.mark_incomplete();
          return;
        }
        if (bnode) {
          const BNode& bn = g_.bnode(idx);
          Vec2 dir = unit_or_zero(perp(site_grad(s_[a], bn.p) - site_grad(s_[b], bn.p)));
          if (dir.dot(bn.inward) < 0.0) dir = -dir;
          probe_arc(bn.p, dir, a, b);
          continue;
        }
        const Node& n = g_.node(idx);
        if (n.tie.size() == 3) {
          // The (a, b) arc leaves the node where the third site c falls behind:
          // (grad d_c - grad d_a) . dir > 0.
          const std::size_t c = n.tie[0] != a && n.tie[0] != b   ? n.tie[0]
                                : n.tie[1] != a && n.tie[1] != b ? n.tie[1]
                                                                 : n.tie[2];
          const Vec2 ga = site_grad(s_[a], n.p);
          Vec2 dir = unit_or_zero(perp(ga - site_grad(s_[b], n.p)));
          if ((site_grad(s_[c], n.p) - ga).dot(dir) < 0.0) dir = -dir;
          probe_arc(n.p, dir, a, b);
        } else {
          for (const std::size_t e : g_.node_ends(idx)) {
            if (pair_key(g_.end(e).pair) == key) probe_arc(g_.end(e).start, g_.end(e).dir, a, b);
          }
        }
      }
    }
    if (g_.node_count() == before) break;
  }
  // 2. The certified tracer on the arcs of the pairs still odd (and of the pairs the nodes it
  //    finds make odd).
  std::unordered_set<std::uint64_t> active;
  for (int round = 0; round < 32; ++round) {
    odd_pairs(odd);
    if (odd.empty()) return;
    const std::size_t before_active = active.size(), before_nodes = g_.node_count();
    active.insert(odd.begin(), odd.end());
    g_.trace_all(&active);
    if (!budget_left()) {
      g_.mark_incomplete();
      return;
    }
    if (active.size() == before_active && g_.node_count() == before_nodes) break;
  }
  // 3. Three segments crossing almost at one point: more solves of their triple there (the
  //    triples that the nodes found since step 1 make odd).
  odd_pairs(odd);
  if (odd.empty()) return;
  if (probe_concurrent_crossings(odd)) {
    odd_pairs(odd);
    if (odd.empty()) return;
  }
  // 4. Still odd (e.g. an arc the tracer could not follow): trace everything.
  g_.trace_all();
}

}  // namespace tacit::elvd_detail

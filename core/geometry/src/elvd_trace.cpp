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
    evals_ += 2;
    const double g = site_dist_grad(A, p, ga) - site_dist_grad(B, p, gb);
    if (std::abs(g) < kSolveTol) return true;
    const Vec2 gr = ga - gb;
    const double g2 = gr.squared_norm();
    if (!(g2 > 1e-20)) return false;
    p -= gr * (g / g2);
  }
  evals_ += 2;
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
    evals_ += 2;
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
  grid_.for_within(n.p, n.d + kMaxProbe * kLipschitz / kStepSafety, [&](std::size_t l) {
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
        grid_.for_within(q, da, [&](std::size_t l) {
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

ArcResult Builder::trace(const End& e) {
  ArcResult r;
  const std::size_t a = e.pair[0], b = e.pair[1];
  const std::size_t n = s_.size();
  const Vec2 origin = e.node != kNone ? nodes_[e.node].p : bnodes_[e.bnode].p;
  std::vector<char>& start_tie = scratch_tie_;
  start_tie.assign(n, 0);
  if (e.node != kNone) {
    for (std::size_t l : nodes_[e.node].tie) start_tie[l] = 1;
  }
  r.points.reserve(32);
  r.points.push_back(origin);
  Vec2 p = e.start, t = e.dir;
  if (e.node != kNone) r.points.push_back(p);
  const auto singular = common_zero_set(s_[a], s_[b]);

  // The sites that can limit a step: those with gap_l = d_l - d_a < refresh (found through the
  // grid), with exact gap, its rate of change along the tangent and a curvature bound for the
  // quadratic step rule below. Any other site has gap >= refresh and allows steps up to
  // 0.2 x refresh; refresh follows the step length, so steps can grow by at most that factor.
  double refresh = 12.0 * opt_.max_step;
  std::vector<NearSite>& near = scratch_near_;
  double curv_a = 0.0, curv_b = 0.0;
  double gmin = 0.0;        // gap of the returned site
  double near_bound = 0.0;  // every site not in `near` has a gap >= this
  auto update = [&](Vec2 q, Vec2 tq) {
    near_bound = refresh;
    Vec2 ga_q, gb_q, gl;
    evals_ += 2;
    const double da = site_dist_grad_curv(s_[a], q, ga_q, curv_a);
    site_dist_grad_curv(s_[b], q, gb_q, curv_b);
    std::size_t m = kNone;
    gmin = std::numeric_limits<double>::infinity();
    near.clear();
    grid_.for_within(q, da + refresh, [&](std::size_t l) {
      if (l == a || l == b) return;
      ++evals_;
      double cl;
      const double v = site_dist_grad_curv(s_[l], q, gl, cl) - da;
      if (!(v < refresh)) return;
      near.push_back({l, v, (gl - ga_q).dot(tq), cl});
      if (v < gmin) {
        gmin = v;
        m = l;
      }
    });
    return m;
  };
  // Gaps at q into out (for the rare certifications): exact below cap, cap (a lower bound) for
  // the sites the grid rules out; returns the argmin.
  auto full_gaps = [&](Vec2 q, std::vector<double>& out, double cap) {
    out.assign(n, cap);
    const double da = d(a, q);
    std::size_t m = kNone;
    grid_.for_within(q, da + cap, [&](std::size_t l) {
      if (l == a || l == b) return;
      out[l] = std::min(cap, d(l, q) - da);
      if (m == kNone || out[l] < out[m]) m = l;
    });
    return m;
  };
  // Finishes the arc at node (a, b, m) solved from q; true on success.
  auto finish_at_node = [&](std::size_t m, Vec2 q) {
    const auto x = solve_triple({a, b, m}, q);
    if (!x || !b_.strictly_contains(*x)) return false;
    if (intruder(*x, {a, b, m}) != kNone) return false;
    const std::size_t ni = add_node(*x, d(a, *x));
    r.points.push_back(nodes_[ni].p);
    r.to_node = ni;
    r.ok = true;
    return true;
  };

  auto focus_scale = [&](Vec2 q) {
    double r = std::numeric_limits<double>::infinity();
    for (const Site* st : {&s_[a], &s_[b]}) {
      if (!st->point) r = std::min({r, len(q - st->a), len(q - st->b)});
    }
    return r;
  };
  std::size_t m = update(p, t);
  double kappa = 0.0;  // curvature of the arc, estimated from the last step
  std::size_t prev_m = kNone;
  double prev_gm = 0.0, last_moved = 0.0;
  std::size_t last_try_site = kNone;
  double last_try_gap = 0.0;
  std::vector<double>& ga = scratch_ga_;  // scratch for certifications
  std::vector<double>& gb = scratch_gb_;
  const Vec2 out_normal[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  // A bisector arc inside the bounds is far shorter than this; longer means the trace is lost
  // (e.g. circling a closed loop).
  const double max_length = 50.0 * ((b_.xmax - b_.xmin) + (b_.ymax - b_.ymin));
  double length = 0.0;
  for (int step = 0; step < 1000000; ++step) {
    if (!budget_left() || length > max_length) return r;
    // Step length: no site may enter within it (Lipschitz), except the sites tied at the start
    // node, which move away from the start at first (allowed to grow geometrically).
    //   Rigorous: gap_l is 4-Lipschitz, so h <= gap_l / 4 is always safe.
    //   Quadratic: along the arc gap_l(s) >= gap_l - r s - K s^2 / 2 with r its current rate of
    //   decrease and K a bound of its second derivative (site Hessians, doubled for the change
    //   over the step, plus 4 x the arc curvature); h stays below that model's first zero. This
    //   is what lets the steps grow away from nodes and shrink quickly towards them.
    const double traveled = len(p - origin);
    const double kappa_term = 6.0 * kappa;
    double h = opt_.max_step;
    h = std::min(h, kStepSafety * near_bound / kLipschitz);  // the sites not in `near`
    for (const NearSite& ns : near) {
      const double g = std::max(ns.gap, 0.0);
      const double r_dec = std::max(0.0, -ns.rate);
      const double k = 2.0 * (ns.curv + std::max(curv_a, curv_b)) + kappa_term;
      const double disc = r_dec * r_dec + 2.0 * k * g;
      const double quad =
          std::isfinite(disc) && disc > 0.0 ? 2.0 * g / (r_dec + std::sqrt(disc)) : 0.0;
      // K holds while every focus involved stays at more than half its distance (0.5 / curv is
      // at most half the distance to the nearest focus).
      const double valid = 0.5 / std::max({ns.curv, curv_a, curv_b});
      double hl = std::max(kStepSafety * g / kLipschitz, kStepSafety * std::min(quad, valid));
      if (start_tie[ns.l]) hl = std::max(hl, 0.5 * traveled);
      h = std::min(h, hl);
    }
    // The bisector itself bends on the scale of the distance to the foci of a segment site a or b
    // (the bisector of two point sites is straight); a step much longer than that could let the
    // corrector land on another branch.
    h = std::min(h, std::max(0.5 * focus_scale(p), 1e-4));
    // The arc cannot leave the bounds within the distance to their boundary: without this a long
    // step could cut across a small cap of the arc outside the bounds and miss the exit. Sides
    // the arc clearly heads away from do not limit the step.
    const double to_side[4] = {p.y - b_.ymin, b_.xmax - p.x, b_.ymax - p.y, p.x - b_.xmin};
    for (int k = 0; k < 4; ++k) {
      if (t.dot(out_normal[k]) > -0.5) {
        h = std::min(h, std::max(kStepSafety * to_side[k], opt_.boundary_tolerance));
      }
    }
    h = std::max(h, 1e-9);

    // A node ahead (the gap of site m shrinks and would vanish within two steps): try to reach it
    // directly (Newton on the triple), certified below.
    const bool approaching = m != kNone && m == prev_m && gmin >= 0.0 && gmin < prev_gm &&
                             last_moved > 0.0 &&
                             gmin / ((prev_gm - gmin) / last_moved) < 2.0 * opt_.max_step;
    if (approaching && h < opt_.max_step && !start_tie[m] &&
        (m != last_try_site || gmin < 0.5 * last_try_gap)) {
      last_try_site = m;
      last_try_gap = gmin;
      const auto x = solve_triple({a, b, m}, p);
      if (x && (*x - p).dot(t) > 0.0 && len(*x - p) < 2.0 && b_.strictly_contains(*x) &&
          intruder(*x, {a, b, m}) == kNone) {
        // Certify the chord p -> x: sample it, put the samples on the bisector and check that no
        // site other than m can come nearer than a, b in between (Lipschitz on each piece).
        const double chord = len(*x - p);
        const int pieces = std::max(2, static_cast<int>(std::ceil(chord / opt_.max_step)));
        std::vector<Vec2> fill;
        const double cap = 10.0 * chord + 1e-9;  // >= 4 x any piece
        full_gaps(p, ga, cap);
        bool ok = true;
        Vec2 prev = p;
        for (int k = 1; k <= pieces && ok; ++k) {
          const Vec2 lin = p + (*x - p) * (double(k) / pieces);
          Vec2 q = lin;
          if (k < pieces && (!correct(q, a, b) || len(q - lin) > 0.3 * chord)) {
            ok = false;
            break;
          }
          full_gaps(q, gb, cap);
          const double piece = len(q - prev) * 1.2;
          for (std::size_t l = 0; l < n && ok; ++l) {
            if (l == a || l == b) continue;
            if (l == m) {
              if (k < pieces && gb[l] <= 0.0) ok = false;
              continue;
            }
            if (ga[l] + gb[l] < kLipschitz * piece) ok = false;
          }
          ga.swap(gb);
          prev = q;
          if (k < pieces) fill.push_back(q);
        }
        if (ok) {
          r.points.insert(r.points.end(), fill.begin(), fill.end());
          const std::size_t ni = add_node(*x, d(a, *x));
          r.points.push_back(nodes_[ni].p);
          r.to_node = ni;
          r.ok = true;
          return r;
        }
      }
    }

    // Singular point ahead (the two site segments cross there and so do two branches of the
    // bisector): approach it with halving steps, then jump across it by reflection, which keeps
    // the arc on its own branch (the branches are straight lines through it, to first order).
    Vec2 q, tn;
    bool stepped = false;
    bool jumped = false;
    if (singular) {
      const Vec2 x = closest_on_segment(p, singular->first, singular->second);
      const double delta = len(p - x);
      if ((x - p).dot(t) > 0.0 && delta <= 1.5 * h) {
        if (delta > kSingularJump) {
          h = std::min(h, 0.5 * delta);
        } else {
          // Reflected point, put back on the bisector by a 1-D search across the straight
          // continuation (a free Newton correction this close to the singular point could slide
          // onto the other branch).
          const Vec2 dir = delta > 1e-9 ? (x - p) / delta : t;
          const double r0 = std::max(delta, 0.5 * kSingularJump);
          const Vec2 c0 = x + dir * r0, nrm = perp(dir);
          auto g_at = [&](double u) {
            const Vec2 y = c0 + nrm * u;
            return d(a, y) - d(b, y);
          };
          double lo = -0.5 * r0, hi = 0.5 * r0;
          double glo = g_at(lo), ghi = g_at(hi);
          if ((glo < 0.0) != (ghi < 0.0)) {
            for (int k = 0; k < 60 && hi - lo > 1e-13; ++k) {
              const double mid = 0.5 * (lo + hi);
              const double gm = g_at(mid);
              if ((gm < 0.0) == (glo < 0.0)) {
                lo = mid;
                glo = gm;
              } else {
                hi = mid;
              }
            }
            q = c0 + nrm * (0.5 * (lo + hi));
            tn = unit_or_zero(perp(site_grad(s_[a], q) - site_grad(s_[b], q)));
            if (tn.dot(dir) < 0.0) tn = -tn;
            stepped = jumped = tn.dot(dir) > 0.7;
          }
        }
      }
    }
    // Predictor-corrector step. The step is accepted when the corrected point continues the arc
    // smoothly (chord and new tangent close to the current tangent); otherwise shorter steps are
    // tried, then longer ones.
    const double h0 = h;
    double shrink = 1.0, grow = 1.0;
    for (int tries = 0; tries < 44 && !stepped; ++tries) {
      if (tries < 34) {
        h = h0 * shrink;
        shrink *= 0.5;
      } else {
        grow *= 2.0;
        h = h0 * grow;
      }
      if (h < 1e-10 || h > std::min(std::max(4.0 * h0, 1e-3), opt_.max_step)) continue;
      q = p + t * h;
      if (!correct(q, a, b)) continue;
      const Vec2 chord = q - p;
      const double cl = len(chord);
      if (!(cl > 0.0) || chord.dot(t) < 0.9 * cl || cl > 2.0 * h) continue;
      tn = unit_or_zero(perp(site_grad(s_[a], q) - site_grad(s_[b], q)));
      if (tn.dot(t) < 0.0) tn = -tn;
      if (tn.dot(t) < 0.7) continue;
      stepped = true;
    }
    if (!stepped) return r;  // cannot follow the bisector

    if (!b_.contains(q)) {
      const std::size_t bi = arrive_boundary(p, q, a, b);
      r.points.push_back(bnodes_[bi].p);
      r.to_bnode = bi;
      r.ok = true;
      return r;
    }
    const double moved = len(q - p);
    prev_m = m;
    prev_gm = m != kNone ? gmin : 0.0;
    std::size_t mq = update(q, tn);
    if (mq != kNone && gmin < 0.0) {
      // A site came nearer within the step: bisect the step length to the entry point.
      double lo = 0.0, hi = h;
      Vec2 x = q;
      for (int k = 0; k < 50 && hi - lo > 1e-12 && !jumped; ++k) {
        const double mid = 0.5 * (lo + hi);
        Vec2 y = p + t * mid;
        if (!correct(y, a, b)) break;
        const std::size_t my = full_gaps(y, ga, near_bound);
        if (my != kNone && ga[my] < 0.0) {
          hi = mid;
          x = y;
          mq = my;
        } else {
          lo = mid;
        }
      }
      mq = full_gaps(x, ga, near_bound);
      if (finish_at_node(mq, x)) return r;
      // The entering site may be one whose equidistant point is just before x.
      for (std::size_t l = 0; l < n; ++l) {
        if (l != a && l != b && l != mq && std::abs(ga[l]) < 1e-6 && finish_at_node(l, x)) {
          return r;
        }
      }
      return r;  // could not resolve the junction
    }
    length += moved;
    last_moved = moved;
    refresh = std::min(12.0 * opt_.max_step, std::max(8.0 * moved, 0.3));
    // Turning angle from the tangent change: |t - tn| = 2 sin(angle / 2) ~ angle (<= 45 deg).
    kappa = jumped ? 0.0 : len(tn - t) * 1.1 / std::max(moved, 1e-12);
    p = q;
    t = tn;
    m = mq;
    r.points.push_back(p);
  }
  return r;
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
    ArcResult r = trace(e);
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

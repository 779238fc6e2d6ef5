// ELVD step 4: following one bisector arc (docs/geometry.md "ELVD").
#include "elvd_arc_tracer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "elvd_builder.hpp"

namespace tacit::elvd_detail {

ArcTracer::ArcTracer(Builder& builder, const End& e, ArcTracerScratch& scratch)
    : builder_(builder),
      s_(builder.sites()),
      scratch_(scratch),
      a_(e.pair[0]),
      b_(e.pair[1]),
      start_at_node_(e.node != kNone),
      origin_(e.node != kNone ? builder.node(e.node).p : builder.bnode(e.bnode).p),
      singular_(common_zero_set(s_[a_], s_[b_])),
      p_(e.start),
      t_(e.dir),
      refresh_(12.0 * builder.options().max_step) {
  std::vector<char>& start_tie = scratch_.start_tie;
  start_tie.assign(s_.size(), 0);
  if (start_at_node_) {
    for (std::size_t l : builder.node(e.node).tie) start_tie[l] = 1;
  }
  r_.points.reserve(32);
  r_.points.push_back(origin_);
  if (start_at_node_) r_.points.push_back(p_);
}

ArcResult ArcTracer::run() {
  const ElvdOptions& opt = builder_.options();
  const Bounds& bounds = builder_.bounds();
  m_ = refresh_near(p_, t_);
  // A bisector arc inside the bounds is far shorter than this; longer means the trace is lost
  // (e.g. circling a closed loop).
  const double max_length = 50.0 * ((bounds.xmax - bounds.xmin) + (bounds.ymax - bounds.ymin));
  double length = 0.0;
  for (int step = 0; step < 1000000; ++step) {
    if (!s_.budget_left() || length > max_length) return std::move(r_);
    double h = step_length();
    // A node ahead: try to reach it directly (Newton on the triple), certified along the chord.
    if (node_ahead() && h < opt.max_step && !scratch_.start_tie[m_] &&
        (m_ != last_try_site_ || gmin_ < 0.5 * last_try_gap_)) {
      if (reach_node_ahead()) return std::move(r_);
    }
    Vec2 q, tn;
    const bool jumped = singular_ && cross_singular_point(h, q, tn);
    if (!jumped && !predictor_corrector(h, q, tn)) return std::move(r_);  // cannot follow it

    if (!bounds.contains(q)) {
      const std::size_t bi = builder_.arrive_boundary(p_, q, a_, b_);
      r_.points.push_back(builder_.bnode(bi).p);
      r_.to_bnode = bi;
      r_.ok = true;
      return std::move(r_);
    }
    const double moved = len(q - p_);
    prev_m_ = m_;
    prev_gm_ = m_ != kNone ? gmin_ : 0.0;
    const std::size_t mq = refresh_near(q, tn);
    if (mq != kNone && gmin_ < 0.0) {
      finish_at_entry(h, q, mq, jumped);
      return std::move(r_);
    }
    length += moved;
    last_moved_ = moved;
    refresh_ = std::min(12.0 * opt.max_step, std::max(8.0 * moved, 0.3));
    // Turning angle from the tangent change: |t - tn| = 2 sin(angle / 2) ~ angle (<= 45 deg).
    kappa_ = jumped ? 0.0 : len(tn - t_) * 1.1 / std::max(moved, 1e-12);
    p_ = q;
    t_ = tn;
    m_ = mq;
    r_.points.push_back(p_);
  }
  return std::move(r_);
}

std::size_t ArcTracer::refresh_near(Vec2 q, Vec2 tq) {
  near_bound_ = refresh_;
  Vec2 ga_q, gb_q, gl;
  s_.count(2);
  const double da = site_dist_grad_curv(s_[a_], q, ga_q, curv_a_);
  site_dist_grad_curv(s_[b_], q, gb_q, curv_b_);
  std::size_t m = kNone;
  gmin_ = std::numeric_limits<double>::infinity();
  std::vector<NearSite>& near = scratch_.near;
  near.clear();
  s_.grid().for_within(q, da + refresh_, [&](std::size_t l) {
    if (l == a_ || l == b_) return;
    s_.count(1);
    double cl;
    const double v = site_dist_grad_curv(s_[l], q, gl, cl) - da;
    if (!(v < refresh_)) return;
    near.push_back({l, v, (gl - ga_q).dot(tq), cl});
    if (v < gmin_) {
      gmin_ = v;
      m = l;
    }
  });
  return m;
}

std::size_t ArcTracer::full_gaps(Vec2 q, std::vector<double>& out, double cap) {
  out.assign(s_.size(), cap);
  const double da = s_.d(a_, q);
  std::size_t m = kNone;
  s_.grid().for_within(q, da + cap, [&](std::size_t l) {
    if (l == a_ || l == b_) return;
    out[l] = std::min(cap, s_.d(l, q) - da);
    if (m == kNone || out[l] < out[m]) m = l;
  });
  return m;
}

bool ArcTracer::finish_at_node(std::size_t m, Vec2 q) {
  const auto x = builder_.solve_triple({a_, b_, m}, q);
  if (!x || !builder_.bounds().strictly_contains(*x)) return false;
  if (builder_.intruder(*x, {a_, b_, m}) != kNone) return false;
  const std::size_t ni = builder_.add_node(*x, s_.d(a_, *x));
  r_.points.push_back(builder_.node(ni).p);
  r_.to_node = ni;
  r_.ok = true;
  return true;
}

double ArcTracer::focus_scale(Vec2 q) const {
  double r = std::numeric_limits<double>::infinity();
  for (const Site* st : {&s_[a_], &s_[b_]}) {
    if (!st->point) r = std::min({r, len(q - st->a), len(q - st->b)});
  }
  return r;
}

double ArcTracer::step_length() const {
  const ElvdOptions& opt = builder_.options();
  const Bounds& bounds = builder_.bounds();
  // Step length: no site may enter within it (Lipschitz), except the sites tied at the start
  // node, which move away from the start at first (allowed to grow geometrically).
  //   Rigorous: gap_l is 4-Lipschitz, so h <= gap_l / 4 is always safe.
  //   Quadratic: along the arc gap_l(s) >= gap_l - r s - K s^2 / 2 with r its current rate of
  //   decrease and K a bound of its second derivative (site Hessians, doubled for the change
  //   over the step, plus 4 x the arc curvature); h stays below that model's first zero. This
  //   is what lets the steps grow away from nodes and shrink quickly towards them.
  const double traveled = len(p_ - origin_);
  const double kappa_term = 6.0 * kappa_;
  double h = opt.max_step;
  h = std::min(h, kStepSafety * near_bound_ / kLipschitz);  // the sites not in `near`
  for (const NearSite& ns : scratch_.near) {
    const double g = std::max(ns.gap, 0.0);
    const double r_dec = std::max(0.0, -ns.rate);
    const double k = 2.0 * (ns.curv + std::max(curv_a_, curv_b_)) + kappa_term;
    const double disc = r_dec * r_dec + 2.0 * k * g;
    const double quad =
        std::isfinite(disc) && disc > 0.0 ? 2.0 * g / (r_dec + std::sqrt(disc)) : 0.0;
    // K holds while every focus involved stays at more than half its distance (0.5 / curv is
    // at most half the distance to the nearest focus).
    const double valid = 0.5 / std::max({ns.curv, curv_a_, curv_b_});
    double hl = std::max(kStepSafety * g / kLipschitz, kStepSafety * std::min(quad, valid));
    if (scratch_.start_tie[ns.l]) hl = std::max(hl, 0.5 * traveled);
    h = std::min(h, hl);
  }
  // The bisector itself bends on the scale of the distance to the foci of a segment site a or b
  // (the bisector of two point sites is straight); a step much longer than that could let the
  // corrector land on another branch.
  h = std::min(h, std::max(0.5 * focus_scale(p_), 1e-4));
  // The arc cannot leave the bounds within the distance to their boundary: without this a long
  // step could cut across a small cap of the arc outside the bounds and miss the exit. Sides
  // the arc clearly heads away from do not limit the step.
  const Vec2 out_normal[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  const double to_side[4] = {p_.y - bounds.ymin, bounds.xmax - p_.x, bounds.ymax - p_.y,
                             p_.x - bounds.xmin};
  for (int k = 0; k < 4; ++k) {
    if (t_.dot(out_normal[k]) > -0.5) {
      h = std::min(h, std::max(kStepSafety * to_side[k], opt.boundary_tolerance));
    }
  }
  return std::max(h, 1e-9);
}

bool ArcTracer::node_ahead() const {
  return m_ != kNone && m_ == prev_m_ && gmin_ >= 0.0 && gmin_ < prev_gm_ && last_moved_ > 0.0 &&
         gmin_ / ((prev_gm_ - gmin_) / last_moved_) < 2.0 * builder_.options().max_step;
}

bool ArcTracer::reach_node_ahead() {
  last_try_site_ = m_;
  last_try_gap_ = gmin_;
  const auto x = builder_.solve_triple({a_, b_, m_}, p_);
  if (!x || !((*x - p_).dot(t_) > 0.0) || !(len(*x - p_) < 2.0) ||
      !builder_.bounds().strictly_contains(*x) || builder_.intruder(*x, {a_, b_, m_}) != kNone) {
    return false;
  }
  std::vector<Vec2> fill;
  if (!certify_chord(*x, fill)) return false;
  r_.points.insert(r_.points.end(), fill.begin(), fill.end());
  const std::size_t ni = builder_.add_node(*x, s_.d(a_, *x));
  r_.points.push_back(builder_.node(ni).p);
  r_.to_node = ni;
  r_.ok = true;
  return true;
}

bool ArcTracer::certify_chord(Vec2 x, std::vector<Vec2>& fill) {
  // Lipschitz on each piece: a site other than m whose gaps at the two ends of a piece sum to
  // more than 4 x its length cannot come nearer than a, b on it.
  const double chord = len(x - p_);
  const int pieces = std::max(2, static_cast<int>(std::ceil(chord / builder_.options().max_step)));
  const double cap = 10.0 * chord + 1e-9;  // >= 4 x any piece
  std::vector<double>& ga = scratch_.ga;
  std::vector<double>& gb = scratch_.gb;
  full_gaps(p_, ga, cap);
  const std::size_t n = s_.size();
  Vec2 prev = p_;
  for (int k = 1; k <= pieces; ++k) {
    const Vec2 lin = p_ + (x - p_) * (double(k) / pieces);
    Vec2 q = lin;
    if (k < pieces && (!builder_.correct(q, a_, b_) || len(q - lin) > 0.3 * chord)) return false;
    full_gaps(q, gb, cap);
    const double piece = len(q - prev) * 1.2;
    for (std::size_t l = 0; l < n; ++l) {
      if (l == a_ || l == b_) continue;
      if (l == m_) {
        if (k < pieces && gb[l] <= 0.0) return false;
        continue;
      }
      if (ga[l] + gb[l] < kLipschitz * piece) return false;
    }
    ga.swap(gb);
    prev = q;
    if (k < pieces) fill.push_back(q);
  }
  return true;
}

bool ArcTracer::cross_singular_point(double& h, Vec2& q, Vec2& tn) {
  // The two site segments cross there and so do two branches of the bisector: approach it with
  // halving steps, then jump across it by reflection, which keeps the arc on its own branch
  // (the branches are straight lines through it, to first order).
  const Vec2 x = closest_on_segment(p_, singular_->first, singular_->second);
  const double delta = len(p_ - x);
  if (!((x - p_).dot(t_) > 0.0 && delta <= 1.5 * h)) return false;
  if (delta > kSingularJump) {
    h = std::min(h, 0.5 * delta);
    return false;
  }
  // Reflected point, put back on the bisector by a 1-D search across the straight continuation
  // (a free Newton correction this close to the singular point could slide onto the other
  // branch).
  const Vec2 dir = delta > 1e-9 ? (x - p_) / delta : t_;
  const double r0 = std::max(delta, 0.5 * kSingularJump);
  const Vec2 c0 = x + dir * r0, nrm = perp(dir);
  auto g_at = [&](double u) {
    const Vec2 y = c0 + nrm * u;
    return s_.d(a_, y) - s_.d(b_, y);
  };
  double lo = -0.5 * r0, hi = 0.5 * r0;
  double glo = g_at(lo), ghi = g_at(hi);
  if ((glo < 0.0) == (ghi < 0.0)) return false;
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
  tn = unit_or_zero(perp(site_grad(s_[a_], q) - site_grad(s_[b_], q)));
  if (tn.dot(dir) < 0.0) tn = -tn;
  return tn.dot(dir) > 0.7;
}

bool ArcTracer::predictor_corrector(double& h, Vec2& q, Vec2& tn) {
  // The step is accepted when the corrected point continues the arc smoothly (chord and new
  // tangent close to the current tangent); otherwise shorter steps are tried, then longer ones.
  const double max_step = builder_.options().max_step;
  const double h0 = h;
  double shrink = 1.0, grow = 1.0;
  for (int tries = 0; tries < 44; ++tries) {
    if (tries < 34) {
      h = h0 * shrink;
      shrink *= 0.5;
    } else {
      grow *= 2.0;
      h = h0 * grow;
    }
    if (h < 1e-10 || h > std::min(std::max(4.0 * h0, 1e-3), max_step)) continue;
    q = p_ + t_ * h;
    if (!builder_.correct(q, a_, b_)) continue;
    const Vec2 chord = q - p_;
    const double cl = len(chord);
    if (!(cl > 0.0) || chord.dot(t_) < 0.9 * cl || cl > 2.0 * h) continue;
    tn = unit_or_zero(perp(site_grad(s_[a_], q) - site_grad(s_[b_], q)));
    if (tn.dot(t_) < 0.0) tn = -tn;
    if (tn.dot(t_) < 0.7) continue;
    return true;
  }
  return false;
}

void ArcTracer::finish_at_entry(double h, Vec2 q, std::size_t mq, bool jumped) {
  // Bisect the step length to the entry point.
  std::vector<double>& ga = scratch_.ga;
  double lo = 0.0, hi = h;
  Vec2 x = q;
  for (int k = 0; k < 50 && hi - lo > 1e-12 && !jumped; ++k) {
    const double mid = 0.5 * (lo + hi);
    Vec2 y = p_ + t_ * mid;
    if (!builder_.correct(y, a_, b_)) break;
    const std::size_t my = full_gaps(y, ga, near_bound_);
    if (my != kNone && ga[my] < 0.0) {
      hi = mid;
      x = y;
      mq = my;
    } else {
      lo = mid;
    }
  }
  mq = full_gaps(x, ga, near_bound_);
  if (finish_at_node(mq, x)) return;
  // The entering site may be one whose equidistant point is just before x.
  for (std::size_t l = 0; l < s_.size(); ++l) {
    if (l != a_ && l != b_ && l != mq && std::abs(ga[l]) < 1e-6 && finish_at_node(l, x)) return;
  }
  // Could not resolve the junction: the arc stays not ok.
}

}  // namespace tacit::elvd_detail

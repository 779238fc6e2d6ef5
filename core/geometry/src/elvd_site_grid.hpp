#pragma once
// Internal to core/geometry: the ELVD builder's spatial index of sites (docs/geometry.md "ELVD").
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "elvd_site.hpp"
#include "elvd_tolerances.hpp"

namespace tacit::elvd_detail {

/// Buckets sites by segment midpoint M for "every site with d(P, s) <= T" queries: since
/// d(P, s) >= 2 |P - M| - |F F'|, only midpoints within (T + max |F F'|) / 2 of P qualify. Small
/// site sets are scanned whole.
class SiteGrid {
 public:
  /// A site as the grid stores it, in cell order (cells row by row, sites of a cell by index;
  /// index order when the grid is off): its midpoint and |F F'| beside its index, so that a
  /// query reads one array.
  struct Item {
    Vec2 mid;
    double sep;
    std::size_t i;
  };

  void build(const std::vector<Site>& s) {
    n_ = s.size();
    enabled_ = n_ > kGridMinSites;
    items_.resize(n_);
    if (!enabled_) {
      for (std::size_t i = 0; i < n_; ++i) items_[i] = {(s[i].a + s[i].b) * 0.5, s[i].sep, i};
      return;
    }
    std::vector<Vec2> mid(n_);
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (std::size_t i = 0; i < n_; ++i) {
      mid[i] = (s[i].a + s[i].b) * 0.5;
      max_sep_ = std::max(max_sep_, s[i].sep);
      x0 = std::min(x0, mid[i].x);
      x1 = std::max(x1, mid[i].x);
      y0 = std::min(y0, mid[i].y);
      y1 = std::max(y1, mid[i].y);
    }
    origin_ = {x0, y0};
    cell_ = std::max({std::sqrt((x1 - x0) * (y1 - y0) / static_cast<double>(n_)), 1e-3,
                      (std::max(x1 - x0, y1 - y0)) / 256.0});
    nx_ = static_cast<int>((x1 - x0) / cell_) + 1;
    ny_ = static_cast<int>((y1 - y0) / cell_) + 1;
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (std::size_t i = 0; i < n_; ++i) ++start_[cell_of(mid[i]) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n_; ++i) items_[fill[cell_of(mid[i])]++] = {mid[i], s[i].sep, i};
  }
  /// Calls f(i) for every site i that can have d(p, i) <= t (and possibly a few more).
  template <class F>
  void for_within(Vec2 p, double t, F&& f) const {
    if (!enabled_) {
      for (std::size_t i = 0; i < n_; ++i) f(i);
      return;
    }
    const double r = 0.5 * (t + max_sep_);
    if (!(r >= 0.0)) return;
    const double r2 = r * r * (1.0 + 1e-12) + 1e-18;
    for_cells(p, r, [&](const Item& it) {
      if ((it.mid - p).squared_norm() <= r2) f(it.i);
    });
  }
  /// for_within() that also drops, before calling f, every site with 2 |p - M| - |F F'| > t by
  /// its own |F F'| (with slack for rounding: 4 |p - M|^2 > (t + |F F'|)^2 (1 + 1e-9) + 1e-12),
  /// which cannot have d(p, i) <= t. The test the callers made on the sites for_within() gave.
  template <class F>
  void for_within_tight(Vec2 p, double t, F&& f) const {
    auto beyond = [t](double q2, double sep) {
      const double reach = t + sep;
      return 4.0 * q2 > reach * reach * (1.0 + 1e-9) + 1e-12;
    };
    if (!enabled_) {
      for (const Item& it : items_) {
        if (!beyond((p - it.mid).squared_norm(), it.sep)) f(it.i);
      }
      return;
    }
    const double r = 0.5 * (t + max_sep_);
    if (!(r >= 0.0)) return;
    const double r2 = r * r * (1.0 + 1e-12) + 1e-18;
    for_cells(p, r, [&](const Item& it) {
      const double q2 = (it.mid - p).squared_norm();
      if (!beyond(q2, it.sep) && q2 <= r2) f(it.i);
    });
  }

  /// The three nearest sites at p, exactly as a scan of all sites in index order would find them
  /// (ties to the lowest index). Visits grid rings around p's cell and stops once no unvisited
  /// site can be nearer than the current third: after rings 0..r every unvisited midpoint M is at
  /// least r * cell from p (p's own cell, clamped, is ring 0), so by d(P, s) >= 2 |P - M| - |F F'|
  /// (triangle inequality: |PF| + |PF'| >= |2P - F - F'| = 2 |P - M|) its distance is at least
  /// 2 r cell - max |F F'|. f gets the sites' Items.
  template <class Dist, class Visit>
  void for_nearest(Vec2 p, Dist&& bound_reached, Visit&& f) const {
    const int cx = cell_index((p.x - origin_.x) / cell_, nx_ - 1);
    const int cy = cell_index((p.y - origin_.y) / cell_, ny_ - 1);
    const int rmax = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    auto visit_span = [&](int iy, int ix0, int ix1) {  // cells ix0..ix1 of row iy: one run
      const std::size_t row = static_cast<std::size_t>(iy) * nx_;
      for (std::size_t k = start_[row + ix0]; k < start_[row + ix1 + 1]; ++k) f(items_[k]);
    };
    for (int r = 0; r <= rmax; ++r) {
      const int ix0 = std::max(cx - r, 0), ix1 = std::min(cx + r, nx_ - 1);
      for (int iy = std::max(cy - r, 0); iy <= std::min(cy + r, ny_ - 1); ++iy) {
        if (iy == cy - r || iy == cy + r) {
          visit_span(iy, ix0, ix1);  // an edge row of the ring
        } else {
          // Inside rows: the ring's left and right cells (the interior was visited before).
          if (cx - r >= 0) visit_span(iy, cx - r, cx - r);
          if (cx + r <= nx_ - 1) visit_span(iy, cx + r, cx + r);
        }
      }
      // 1e-9 relative slack for the rounding of the cell index.
      if (bound_reached(2.0 * r * cell_ * (1.0 - 1e-9) - max_sep_ - 1e-12)) return;
    }
  }
  bool enabled() const { return enabled_; }
  /// The sites in index order (grid off).
  const std::vector<Item>& items() const { return items_; }

 private:
  /// Calls f(item) for the sites of every cell that the square of half-side r around p meets,
  /// row by row (the cells of a row are one run of items_).
  template <class F>
  void for_cells(Vec2 p, double r, F&& f) const {
    const int ix0 = cell_index((p.x - r - origin_.x) / cell_, nx_ - 1);
    const int ix1 = cell_index((p.x + r - origin_.x) / cell_, nx_ - 1);
    const int iy0 = cell_index((p.y - r - origin_.y) / cell_, ny_ - 1);
    const int iy1 = cell_index((p.y + r - origin_.y) / cell_, ny_ - 1);
    for (int iy = iy0; iy <= iy1; ++iy) {
      const std::size_t row = static_cast<std::size_t>(iy) * nx_;
      const std::size_t k1 = start_[row + ix1 + 1];
      for (std::size_t k = start_[row + ix0]; k < k1; ++k) f(items_[k]);
    }
  }
  /// floor(v) clamped to [0, hi]. Clamping first and truncating gives the same integer (on
  /// [0, hi] truncation is floor) without std::floor, which is not a single instruction on plain
  /// x86-64 (it would be 2 % of the certified ELVD's instructions at 100 sites).
  static int cell_index(double v, int hi) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(hi)));
  }
  std::size_t cell_of(Vec2 m) const {
    const int ix = std::clamp(static_cast<int>((m.x - origin_.x) / cell_), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>((m.y - origin_.y) / cell_), 0, ny_ - 1);
    return static_cast<std::size_t>(iy) * nx_ + ix;
  }
  std::size_t n_ = 0;
  bool enabled_ = false;
  double max_sep_ = 0.0, cell_ = 1.0;
  Vec2 origin_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_;
  std::vector<Item> items_;
};

}  // namespace tacit::elvd_detail

#pragma once
// Internal to core/geometry: the ELVD builder's sites with their grid and the budget of
// site-distance evaluations (ElvdOptions::max_evaluations) that every part of the builder draws
// from; the three-nearest query of the boundary scan.
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "elvd_site.hpp"
#include "elvd_site_grid.hpp"

namespace tacit::elvd_detail {

/// The three nearest sites at a point (i1 nearest, i2 second; d1 <= d2 <= d3).
struct Top3 {
  std::size_t i1 = kNone, i2 = kNone, i3 = kNone;
  double d1 = std::numeric_limits<double>::infinity();
  double d2 = std::numeric_limits<double>::infinity();
  double d3 = std::numeric_limits<double>::infinity();
};

/// The deduplicated sites, their grid and the evaluation count. Every distance the builder
/// computes is counted here (d(), or count() where a part evaluates a site directly), so the
/// budget bounds the whole run.
class SiteSet {
 public:
  SiteSet(std::vector<Site> sites, std::size_t max_evaluations)
      : s_(std::move(sites)), max_evaluations_(max_evaluations) {
    grid_.build(s_);
  }

  std::size_t size() const { return s_.size(); }
  const Site& operator[](std::size_t i) const { return s_[i]; }
  const SiteGrid& grid() const { return grid_; }

  /// d(p, site i), counted.
  double d(std::size_t i, Vec2 p) {
    ++evals_;
    return site_dist(s_[i], p);
  }
  /// Counts k evaluations made without d() (with the gradient, for instance).
  void count(std::size_t k) { evals_ += k; }
  bool budget_left() const { return evals_ < max_evaluations_; }

  /// The three nearest sites at p (ties to the lowest index), through the grid when it is on.
  Top3 nearest3(Vec2 p) {
    Top3 t;
    std::size_t& i3 = t.i3;
    // (d, i) < (d', i') lexicographically: the result does not depend on the visiting order.
    auto before = [](double d1, std::size_t i1, double d2, std::size_t i2) {
      return d1 < d2 || (d1 == d2 && i1 < i2);
    };
    auto visit = [&](const SiteGrid::Item& it) {
      // d(p, s) >= 2 |p - M| - |F F'|: a site whose bound exceeds the third distance cannot
      // enter (squared comparison, with slack for rounding).
      const double reach = t.d3 + it.sep;
      if (4.0 * (p - it.mid).squared_norm() > reach * reach * (1.0 + 1e-9) + 1e-12) return;
      const std::size_t i = it.i;
      ++evals_;
      const double di = site_dist(s_[i], p);
      if (before(di, i, t.d1, t.i1)) {
        t.d3 = t.d2;
        i3 = t.i2;
        t.d2 = t.d1;
        t.i2 = t.i1;
        t.d1 = di;
        t.i1 = i;
      } else if (before(di, i, t.d2, t.i2)) {
        t.d3 = t.d2;
        i3 = t.i2;
        t.d2 = di;
        t.i2 = i;
      } else if (before(di, i, t.d3, i3)) {
        t.d3 = di;
        i3 = i;
      }
    };
    if (!grid_.enabled()) {
      for (const SiteGrid::Item& it : grid_.items()) visit(it);
      return t;
    }
    // Unvisited sites are at >= lb: strictly beyond the third nearest, they cannot change it.
    grid_.for_nearest(
        p, [&](double lb) { return lb > t.d3; }, visit);
    return t;
  }

 private:
  std::vector<Site> s_;
  SiteGrid grid_;
  std::size_t max_evaluations_;
  std::size_t evals_ = 0;
};

}  // namespace tacit::elvd_detail

// The certified ELVD (ElvdMode::certified: the seeds completed by the
// parity certificate and marches from segment crossings) against the traced ELVD, itself checked
// against brute force in test_elvd_bruteforce, on the scenes of test_elvd_bruteforce and
// test_elvd_seeds (fixed seeds). What must hold exactly: every node reported is a node by the
// definition, and the boundary nodes are the traced diagram's. The traced nodes it misses, the
// true nodes it finds that the traced diagram misses, and the seeds-only nodes it lacks are
// counted and bounded by what was measured.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "geometry_test_util.hpp"
#include "tacit/core/elvd.hpp"

using namespace tacit;
using tacit::test::has_point;
using tacit::test::seeds_only_options;

namespace {

// Measured with the current code (the counts a change of the certificate must not raise): on
// test_elvd_seeds' scenes the certified mode misses 2 of the 6108 traced nodes (the seeds alone
// 811) and finds 5 true nodes the traced diagram misses; on the 300 stress scenes below it misses
// 30 of 29037 and finds 10 the traced diagram misses. Every miss seen is one of two nodes of the
// same triple, both missing (docs/geometry.md, "What can be missed"). The certified mode's own
// seeds skip the flips to triples solved before and the centroid retry (the certificate makes up
// for them), so the seeds-only nodes are not certified nodes by construction: of those of the
// stress scenes, 1 has no certified node within 1 mm.
constexpr std::size_t kMeasuredSeedsSceneMisses = 2;
constexpr std::size_t kMeasuredSeedsSceneExtra = 5;
constexpr std::size_t kMeasuredStressMisses = 30;
constexpr std::size_t kMeasuredStressExtra = 10;
constexpr std::size_t kMeasuredStressSeedsNotCertified = 1;

ElvdOptions certified() {
  ElvdOptions o;
  o.mode = ElvdMode::certified;
  return o;
}

struct Tally {
  std::size_t reference = 0, missed = 0, missed_by_seeds = 0, extra = 0, scenes = 0;
  std::size_t seeds_not_certified = 0;  // seeds-only nodes with no certified node within 1 mm
  std::size_t incomplete_refs = 0;
};

/// Compares the certified nodes of `sites` with the traced ones; adds to the tally.
void compare(const std::vector<AsymmetricSite>& sites, const Bounds& b, Tally& t) {
  const Elvd ref = elliptical_line_voronoi(sites, b);
  const Elvd cert = elliptical_line_voronoi(sites, b, certified());
  const Elvd seeds = elliptical_line_voronoi(sites, b, seeds_only_options());
  CHECK(cert.complete);
  CHECK(cert.edges.empty());
  CHECK(cert.bisector_polylines.empty());
  const auto foci = test::foci_of(sites);
  for (std::size_t i = 0; i < cert.nodes.size(); ++i) {
    const Vec2 p = cert.nodes[i];
    CAPTURE(p.x, p.y);
    CHECK(b.strictly_contains(p));
    REQUIRE(cert.node_sites[i].size() >= 3);
    // Listed sites tie to 1e-6 m, except in a node merged from nodes closer than merge_distance
    // (1e-4 m: clusters around near-concurrent segment crossings, which the certified mode finds
    // more of), whose site lists are united: a site tied at the other position q (|p - q| <=
    // merge_distance) is within 2 x merge_distance of q's distance at p, and the nearest distance
    // at p is within 2 x merge_distance of q's (2-Lipschitz both), so 4 x merge_distance in all.
    // Far inside the 1 mm asked of V.
    const double dmin = test::min_distance(p, foci);
    for (std::size_t s : cert.node_sites[i]) {
      CHECK(confocal_ellipse_distance(p, foci[s].first, foci[s].second) <= dmin + 4e-4 + 1e-6);
    }
    // Not a node of the reference (within 1 mm): a node the traced diagram missed (it is a node
    // by the definition, checked above).
    if (!has_point(ref.nodes, p, 1e-3)) ++t.extra;
  }
  // The seeds-only nodes are among the certified ones, within 1 mm, but for a measured few: the
  // certified mode's own seeds skip the flips to triples solved before and the centroid retry
  // (the certificate finds what they found, and more), so this does not hold by construction.
  // Within 1 mm and not 1e-9 m: another member of a sub-millimetre cluster of nodes around a
  // near-concurrent crossing.
  for (Vec2 q : seeds.nodes) {
    if (!has_point(cert.nodes, q, 1e-3)) ++t.seeds_not_certified;
  }
  REQUIRE(cert.boundary_nodes.size() == seeds.boundary_nodes.size());
  for (Vec2 q : cert.boundary_nodes) CHECK(has_point(ref.boundary_nodes, q, 1e-9));
  ++t.scenes;
  if (!ref.complete) ++t.incomplete_refs;
  t.reference += ref.nodes.size();
  for (Vec2 q : ref.nodes) {
    if (!has_point(cert.nodes, q, 1e-3)) ++t.missed;
    if (!has_point(seeds.nodes, q, 1e-3)) ++t.missed_by_seeds;
  }
}

}  // namespace

TEST_CASE("elvd certified: the brute-force scenes give the traced nodes") {
  Tally t;
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 1; seed <= 24; ++seed) {
    CAPTURE(seed);
    compare(test::random_sites(seed, 3 + seed % 9, field, 1.2, 0.25, 0.5), field, t);
  }
  const Bounds box{-2.0, -1.5, 2.0, 1.5};
  for (std::uint32_t seed = 50; seed < 62; ++seed) {
    CAPTURE(seed);
    compare(test::random_sites(seed, 4 + seed % 7, box, 2.0, 0.1, 0.3), box, t);
  }
  for (std::uint32_t seed = 900; seed < 910; ++seed) {
    CAPTURE(seed);
    compare(test::random_sites(seed, 7, field, 0.8, 0.0), field, t);
  }
  INFO("reference " << t.reference << ", missed " << t.missed
                    << " (seeds alone: " << t.missed_by_seeds << "), extra " << t.extra
                    << ", seeds-only nodes not certified " << t.seeds_not_certified);
  CHECK(t.reference > 100);
  CHECK(t.missed == 0);
  CHECK(t.extra == 0);
  CHECK(t.seeds_not_certified == 0);
}

TEST_CASE("elvd certified: the seeds test scenes give the traced nodes up to 100 sites") {
  // test_elvd_seeds' scenes: 7 .. 100 sites, f up to 1 or 2.5 m, some point sites, every fourth
  // scene a dense cluster (positions scaled by 0.4).
  Tally t;
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 400; seed < 460; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 7 + (seed * 13) % 94;
    const double f_max = seed % 3 == 0 ? 2.5 : 1.0;
    const double p_point = seed % 5 == 0 ? 0.3 : 0.0;
    auto sites = test::random_sites(seed, n, field, f_max, p_point);
    if (seed % 4 == 3) {
      for (auto& s : sites) s.at = s.at * 0.4;
    }
    compare(sites, field, t);
  }
  INFO("reference " << t.reference << ", missed " << t.missed
                    << " (seeds alone: " << t.missed_by_seeds << "), extra " << t.extra
                    << ", incomplete references " << t.incomplete_refs
                    << ", seeds-only nodes not certified " << t.seeds_not_certified);
  CHECK(t.reference > 5000);
  CHECK(t.missed_by_seeds > 500);  // not vacuous: the seeds alone miss many of these
  // Not zero: parity cannot see two missing nodes of the same triple (docs/geometry.md).
  CHECK(t.missed <= kMeasuredSeedsSceneMisses);
  CHECK(t.extra <= kMeasuredSeedsSceneExtra);
  CHECK(t.seeds_not_certified == 0);
}

TEST_CASE("elvd certified: 300 stress scenes of six kinds give the traced nodes") {
  // 3 .. 100 sites on the SPL field; by seed % 6: f up to 2.5 m; dense cluster (x 0.4); all
  // f = 1 m with unit headings (as tacit-bench); dense with f up to 2.5 m; 30 % point sites;
  // sites up to 1 m outside the bounds. Scenes whose traced reference is incomplete are skipped.
  Tally t;
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    CAPTURE(seed);
    std::mt19937 rng(seed * 7919u + 1);
    const int kind = static_cast<int>(seed % 6);
    const std::size_t n = 3 + rng() % 98;
    const double f_max = (kind == 0 || kind == 3) ? 2.5 : 1.0;
    const double p_point = kind == 4 ? 0.3 : 0.0;
    auto sites = test::random_sites(seed, n, field, f_max, p_point, kind == 5 ? 1.0 : 0.0);
    if (kind == 1 || kind == 3) {
      for (auto& s : sites) s.at = s.at * 0.4;
    }
    if (kind == 2) {
      for (auto& s : sites) {
        s.f = 1.0;
        s.dir = s.dir * (1.0 / std::sqrt(s.dir.squared_norm()));
      }
    }
    if (!elliptical_line_voronoi(sites, field).complete) {
      ++t.incomplete_refs;
      continue;
    }
    compare(sites, field, t);
  }
  INFO("reference " << t.reference << ", missed " << t.missed
                    << " (seeds alone: " << t.missed_by_seeds << "), extra " << t.extra
                    << ", incomplete references " << t.incomplete_refs
                    << ", seeds-only nodes not certified " << t.seeds_not_certified);
  CHECK(t.reference > 25000);
  CHECK(t.missed_by_seeds > 1000);
  CHECK(t.missed <= kMeasuredStressMisses);
  CHECK(t.extra <= kMeasuredStressExtra);
  CHECK(t.seeds_not_certified <= kMeasuredStressSeedsNotCertified);
}

#include "tacit/core/dbscan.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tacit {
namespace {

constexpr int kUnvisited = -2;

// Indices of all points within eps of points[i] (including i), in input order.
void region_query(std::span<const Vec2> points, std::size_t i, double eps2,
                  std::vector<std::size_t>& out) {
  out.clear();
  for (std::size_t j = 0; j < points.size(); ++j) {
    if ((points[j] - points[i]).squared_norm() <= eps2) out.push_back(j);
  }
}

}  // namespace

std::vector<int> dbscan(std::span<const Vec2> points, double eps, std::size_t min_pts) {
  if (!std::isfinite(eps) || eps < 0.0) {
    throw std::invalid_argument("dbscan: eps must be finite and >= 0, got " + std::to_string(eps));
  }
  if (min_pts < 1) throw std::invalid_argument("dbscan: min_pts must be >= 1");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!is_finite(points[i])) {
      throw std::invalid_argument("dbscan: point " + std::to_string(i) + " is not finite");
    }
  }

  const double eps2 = eps * eps;
  std::vector<int> label(points.size(), kUnvisited);
  std::vector<std::size_t> neighbours;
  std::vector<std::size_t> expansion;
  std::vector<std::size_t> seeds;  // FIFO of the cluster being grown (from `head` on), reused
  neighbours.reserve(points.size());
  expansion.reserve(points.size());
  seeds.reserve(points.size());
  int next_cluster = 0;

  for (std::size_t i = 0; i < points.size(); ++i) {
    if (label[i] != kUnvisited) continue;
    region_query(points, i, eps2, neighbours);
    if (neighbours.size() < min_pts) {
      label[i] = kDbscanNoise;  // may still become a border point of a later cluster
      continue;
    }
    const int cluster = next_cluster++;
    label[i] = cluster;
    seeds.assign(neighbours.begin(), neighbours.end());
    for (std::size_t head = 0; head < seeds.size(); ++head) {
      const std::size_t q = seeds[head];
      if (label[q] == kDbscanNoise) {
        label[q] = cluster;  // border point: first cluster to reach it keeps it
        continue;            // it was already found to be non-core
      }
      if (label[q] != kUnvisited) continue;
      label[q] = cluster;
      region_query(points, q, eps2, expansion);
      if (expansion.size() >= min_pts)
        seeds.insert(seeds.end(), expansion.begin(), expansion.end());
    }
  }

  // Renumber in order of first appearance in the input.
  std::vector<int> remap(static_cast<std::size_t>(next_cluster), -1);
  int renumbered = 0;
  for (int& l : label) {
    if (l < 0) continue;
    int& m = remap[static_cast<std::size_t>(l)];
    if (m < 0) m = renumbered++;
    l = m;
  }
  return label;
}

std::size_t dbscan_cluster_count(std::span<const int> labels) {
  int max_label = -1;
  for (int l : labels) max_label = l > max_label ? l : max_label;
  return static_cast<std::size_t>(max_label + 1);
}

}  // namespace tacit

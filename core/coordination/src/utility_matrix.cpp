#include "tacit/core/utility_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "tacit/core/small_stable_sort.hpp"
#include "tacit/core/voronoi_correction.hpp"
#include "tacit/core/voronoi_nodes.hpp"

namespace tacit {

void validate(const UtilityParams& p) {
  if (!std::isfinite(p.distance_scale) || !(p.distance_scale > 0.0)) {
    throw std::invalid_argument("UtilityParams: distance_scale must be finite and > 0");
  }
  if (!std::isfinite(p.persistence_decay) || !(p.persistence_decay > 0.0) ||
      p.persistence_decay > 1.0) {
    throw std::invalid_argument("UtilityParams: persistence_decay must be in (0, 1]");
  }
  if (!std::isfinite(p.correction_weight) || p.correction_weight < 0.0) {
    throw std::invalid_argument("UtilityParams: correction_weight must be finite and >= 0");
  }
  if (!std::isfinite(p.correction_alpha) || p.correction_alpha < 0.0) {
    throw std::invalid_argument("UtilityParams: correction_alpha must be finite and >= 0");
  }
  if (p.path_samples < 1) throw std::invalid_argument("UtilityParams: path_samples must be >= 1");
}

void validate(const FilterParams& p) {
  if (p.mandatory_field_roles < 0) {
    throw std::invalid_argument("FilterParams: mandatory_field_roles must be >= 0");
  }
  if (!std::isfinite(p.min_separation) || p.min_separation < 0.0) {
    throw std::invalid_argument("FilterParams: min_separation must be finite and >= 0");
  }
  if (!std::isfinite(p.max_offset) || p.max_offset < 0.0) {
    throw std::invalid_argument("FilterParams: max_offset must be finite and >= 0");
  }
}

double utility(const UemAgent& agent, const Task& task, const UtilityWeights& w,
               const UtilityParams& p, double now) {
  const Vec2 to_target = task.target - agent.pose.position;
  const double d = to_target.norm();
  const double distance_term = w.distance / (1.0 + d / p.distance_scale);
  const double phi = d < 1e-3 ? 0.0 : normalize_angle(to_target.angle() - agent.pose.heading);
  const double heading_term = w.heading * (1.0 + std::cos(phi)) / 2.0;
  double persistence_term = 0.0;
  if (agent.held_role && *agent.held_role == task.role) {
    const double age = std::max(0.0, now - agent.held_since);
    persistence_term = w.persistence * std::pow(p.persistence_decay, age);
  }
  return distance_term + heading_term + persistence_term;
}

UtilityMatrix build_uem(std::span<const UemAgent> agents, std::span<const Task> tasks,
                        const UtilityWeights& weights, const UtilityParams& params, double now) {
  if (!std::isfinite(now)) throw std::invalid_argument("build_uem: now is not finite");
  for (const UemAgent& a : agents) {
    if (!is_finite(a.pose.position) || !std::isfinite(a.pose.heading)) {
      throw std::invalid_argument("build_uem: pose of robot " + std::to_string(a.robot) +
                                  " is not finite");
    }
    if (a.held_role && !std::isfinite(a.held_since)) {
      throw std::invalid_argument("build_uem: held_since of robot " + std::to_string(a.robot) +
                                  " is not finite");
    }
  }
  for (const Task& t : tasks) {
    if (!is_finite(t.target)) {
      throw std::invalid_argument("build_uem: target of task '" + t.name + "' is not finite");
    }
  }
  UtilityMatrix u(static_cast<Eigen::Index>(agents.size()),
                  static_cast<Eigen::Index>(tasks.size()));
  for (std::size_t i = 0; i < agents.size(); ++i) {
    for (std::size_t j = 0; j < tasks.size(); ++j) {
      u(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          utility(agents[i], tasks[j], weights, params, now);
    }
  }
  return u;
}

namespace {

/// mean_k W(from + (to − from)·k/K) over prepared sites; with a memo, the k = K sample is taken
/// from it when its point is bit-for-bit the memo's (the same sum, so the same result).
double path_correction_prepared(Vec2 from, Vec2 to, const VoronoiSites& sites,
                                const UtilityParams& params, detail::PathEndMemo* memo) {
  const int k = std::max(1, params.path_samples);
  const double alpha = params.correction_alpha;
  double sum = 0.0;
  for (int s = 1; s <= k; ++s) {
    const Vec2 v = from + (to - from) * (static_cast<double>(s) / k);
    if (s == k && memo != nullptr) {
      if (!memo->valid || !(memo->v.x == v.x && memo->v.y == v.y)) {
        memo->valid = true;
        memo->v = v;
        memo->w = voronoi_correction(v, sites, alpha);
      }
      sum += memo->w;
    } else {
      sum += voronoi_correction(v, sites, alpha);
    }
  }
  return sum / k;
}

}  // namespace

double path_correction(Vec2 from, Vec2 to, std::span<const AsymmetricSite> obstacles,
                       const UtilityParams& params) {
  if (obstacles.empty()) return 0.0;
  if (!is_finite(from) || !is_finite(to)) {
    throw std::invalid_argument("path_correction: path ends must be finite");
  }
  if (!std::isfinite(params.correction_alpha) || params.correction_alpha < 0.0) {
    throw std::invalid_argument("path_correction: correction_alpha must be finite and >= 0");
  }
  VoronoiSites sites;
  prepare_voronoi_sites(obstacles, sites);
  return path_correction_prepared(from, to, sites, params, nullptr);
}

VoronoiCellCorrection::VoronoiCellCorrection(std::span<const UemAgent> agents,
                                             std::span<const Task> tasks,
                                             std::span<const AsymmetricSite> obstacles,
                                             const UtilityParams& params)
    : agents_(agents), tasks_(tasks), params_(params) {
  if (obstacles.empty() || params.correction_weight == 0.0) return;
  for (const AsymmetricSite& o : obstacles) {
    if (!is_finite(o.at) || !is_finite(o.dir) || !std::isfinite(o.f)) {
      throw std::invalid_argument("apply_voronoi_correction: obstacle site is not finite");
    }
  }
  for (const UemAgent& a : agents) {
    if (!is_finite(a.pose.position)) {
      throw std::invalid_argument("apply_voronoi_correction: agent position is not finite");
    }
  }
  for (const Task& t : tasks) {
    if (!is_finite(t.target)) {
      throw std::invalid_argument("apply_voronoi_correction: task target is not finite");
    }
  }
  if (!std::isfinite(params.correction_alpha) || params.correction_alpha < 0.0) {
    throw std::invalid_argument(
        "apply_voronoi_correction: correction_alpha must be finite and >= 0");
  }
  // The sites once (checked above), then W at the K samples of every path asked for; W at the
  // shared end point (the task target) once per column.
  prepare_voronoi_sites(obstacles, sites_);
  memo_.resize(tasks.size());
  active_ = true;
}

double VoronoiCellCorrection::corrected(double u, std::size_t i, std::size_t j) {
  if (!active_) return u;
  const double w = path_correction_prepared(agents_[i].pose.position, tasks_[j].target, sites_,
                                            params_, &memo_[j]);
  return std::max(0.0, u - params_.correction_weight * w);
}

void apply_voronoi_correction(UtilityMatrix& uem, std::span<const UemAgent> agents,
                              std::span<const Task> tasks,
                              std::span<const AsymmetricSite> obstacles,
                              const UtilityParams& params) {
  if (uem.rows() != static_cast<Eigen::Index>(agents.size()) ||
      uem.cols() != static_cast<Eigen::Index>(tasks.size())) {
    throw std::invalid_argument("apply_voronoi_correction: matrix size differs from inputs");
  }
  VoronoiCellCorrection correction(agents, tasks, obstacles, params);
  for (std::size_t j = 0; j < tasks.size(); ++j) {
    for (std::size_t i = 0; i < agents.size(); ++i) {
      double& cell = uem(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      cell = correction.corrected(cell, i, j);
    }
  }
}

TaskSelection select_tasks(std::span<const Task> tasks, std::size_t n, std::span<const Vec2> nodes,
                           const FilterParams& params) {
  for (const Vec2& v : nodes) {
    if (!is_finite(v)) throw std::invalid_argument("select_tasks: a V node is not finite");
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> node_dist(tasks.size(), kInf);
  if (!nodes.empty()) {
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const std::optional<std::size_t> k = nearest_node(tasks[t].target, nodes);
      if (k) node_dist[t] = distance(tasks[t].target, nodes[*k]);
    }
  }

  // Distinct roles in rank order, with their primary (first-listed) task.
  std::vector<Role> roles;
  std::vector<std::size_t> primary;
  roles.reserve(tasks.size());
  primary.reserve(tasks.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (tasks[t].role == Role::goalie) continue;
    if (std::find(roles.begin(), roles.end(), tasks[t].role) == roles.end()) {
      roles.push_back(tasks[t].role);
      primary.push_back(t);
    }
  }
  const std::size_t slots = std::min(n, roles.size());

  std::vector<std::size_t> kept;
  std::vector<bool> kept_mandatory;
  std::vector<Role> used;
  kept.reserve(slots);
  kept_mandatory.reserve(slots);
  used.reserve(slots);
  auto keep = [&](std::size_t t, bool mandatory) {
    kept.push_back(t);
    kept_mandatory.push_back(mandatory);
    used.push_back(tasks[t].role);
  };
  auto role_free = [&](Role r) { return std::find(used.begin(), used.end(), r) == used.end(); };

  const std::size_t mandatory =
      std::min(slots, static_cast<std::size_t>(params.mandatory_field_roles));
  for (std::size_t r = 0; r < mandatory; ++r) keep(primary[r], true);

  if (nodes.empty()) {
    for (std::size_t r = mandatory; r < slots; ++r) keep(primary[r], false);
  } else {
    std::vector<std::size_t> order;
    order.reserve(tasks.size());
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      if (tasks[t].role != Role::goalie) order.push_back(t);
    }
    // Input is in rank order, so a stable sort by distance breaks ties by rank.
    small_stable_sort(order.begin(), order.end(),
                      [&](std::size_t a, std::size_t b) { return node_dist[a] < node_dist[b]; });
    for (int pass = 0; pass < 2 && kept.size() < slots; ++pass) {
      for (std::size_t t : order) {
        if (kept.size() >= slots) break;
        if (!role_free(tasks[t].role)) continue;
        bool compatible = true;
        if (pass == 0) {
          for (std::size_t k : kept) {
            if (distance(tasks[t].target, tasks[k].target) < params.min_separation) {
              compatible = false;
              break;
            }
          }
        }
        if (compatible) keep(t, false);
      }
    }
  }

  // Rank order for the columns.
  std::vector<std::size_t> idx(kept.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  small_stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return tasks[kept[a]].rank < tasks[kept[b]].rank;
  });
  TaskSelection sel;
  sel.columns.reserve(idx.size());
  sel.mandatory.reserve(idx.size());
  sel.node_distance.reserve(idx.size());
  for (std::size_t i : idx) {
    sel.columns.push_back(kept[i]);
    sel.mandatory.push_back(kept_mandatory[i]);
    sel.node_distance.push_back(node_dist[kept[i]]);
  }
  return sel;
}

std::vector<Task> refine_targets(std::span<const Task> tasks, const TaskSelection& selection,
                                 std::span<const Vec2> nodes, const FilterParams& params,
                                 const FieldDimensions& field, double field_margin) {
  std::vector<Task> out;
  out.reserve(selection.columns.size());
  for (std::size_t c = 0; c < selection.columns.size(); ++c) {
    Task t = tasks[selection.columns[c]];
    const bool movable = !selection.mandatory[c] || params.refine_mandatory;
    if (movable && !nodes.empty()) {
      if (const std::optional<std::size_t> k = nearest_node(t.target, nodes)) {
        t.target = clamp_to_field(offset_toward(t.target, nodes[*k], params.max_offset), field,
                                  field_margin);
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace tacit

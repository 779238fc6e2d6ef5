#include "tacit/core/coordinate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tacit/core/small_stable_sort.hpp"

namespace tacit {
namespace {

bool available(const AgentState& a) {
  return a.active && !a.fallen && !a.penalized;
}

}  // namespace

std::string_view to_string(Method method) {
  return method == Method::optimal ? "optimal" : "greedy";
}

std::optional<Method> method_from_string(std::string_view name) {
  if (name == "greedy") return Method::greedy;
  if (name == "optimal" || name == "hungarian") return Method::optimal;
  return std::nullopt;
}

void validate(const CoordinationParams& p) {
  validate(p.context);
  validate(p.profiles.attack);
  validate(p.profiles.defend);
  validate(p.profiles.ball_lost);
  validate(p.tasks, p.field);
  validate(p.utility);
  validate(p.filter);
}

const PersistenceEntry* PersistenceState::find(RobotId robot) const {
  for (const PersistenceEntry& e : entries) {
    if (e.robot == robot) return &e;
  }
  return nullptr;
}

const AgentAssignment* TeamAssignment::find(RobotId robot) const {
  for (const AgentAssignment& a : agents) {
    if (a.robot == robot) return &a;
  }
  return nullptr;
}

PersistenceState persistence_from_reported(const DistributedWorldModel& dwm, double since) {
  PersistenceState s;
  s.entries.reserve(dwm.team.size());
  for (const AgentState& a : dwm.team) {
    if (const std::optional<Role> r = role_from_id(a.role))
      s.entries.push_back({a.robot, *r, since});
  }
  small_stable_sort(
      s.entries.begin(), s.entries.end(),
      [](const PersistenceEntry& x, const PersistenceEntry& y) { return x.robot < y.robot; });
  return s;
}

namespace {

/// Throws std::invalid_argument for a non-finite time, ball or obstacle site.
void check_finite_inputs(const DistributedWorldModel& dwm,
                         std::span<const AsymmetricSite> obstacles, double now) {
  if (!std::isfinite(now)) throw std::invalid_argument("coordinate: now is not finite");
  if (!is_finite(dwm.ball.position)) {
    throw std::invalid_argument("coordinate: ball position is not finite");
  }
  for (const AsymmetricSite& o : obstacles) {
    if (!is_finite(o.at) || !is_finite(o.dir) || !std::isfinite(o.f)) {
      throw std::invalid_argument("coordinate: an obstacle site is not finite");
    }
  }
}

/// The DWM's agents in ascending robot id, whatever the input order. Throws for a robot id that
/// appears twice or an available robot whose pose is not finite.
std::vector<AgentState> sorted_team(const DistributedWorldModel& dwm) {
  std::vector<AgentState> team = dwm.team;
  small_stable_sort(team.begin(), team.end(),
                    [](const AgentState& a, const AgentState& b) { return a.robot < b.robot; });
  for (std::size_t i = 1; i < team.size(); ++i) {
    if (team[i].robot == team[i - 1].robot) {
      throw std::invalid_argument("coordinate: robot id " + std::to_string(team[i].robot) +
                                  " appears twice in the DWM");
    }
  }
  for (const AgentState& a : team) {
    if (available(a) && (!is_finite(a.pose.position) || !std::isfinite(a.pose.heading))) {
      throw std::invalid_argument("coordinate: pose of available robot " + std::to_string(a.robot) +
                                  " is not finite");
    }
  }
  return team;
}

/// The UEM's rows: every available robot but the goalie (who is not auctioned), in robot id
/// order, with the role it holds; their ids go to out.rows.
std::vector<UemAgent> uem_rows(const std::vector<AgentState>& team, RobotId goalie,
                               const PersistenceState& previous, double now, TeamAssignment& out) {
  std::vector<UemAgent> rows;
  rows.reserve(team.size());
  out.rows.reserve(team.size());
  for (const AgentState& a : team) {
    if (!available(a)) continue;
    if (a.robot == goalie) continue;
    UemAgent u;
    u.robot = a.robot;
    u.pose = a.pose;
    if (const PersistenceEntry* e = previous.find(a.robot)) {
      u.held_role = e->role;
      u.held_since = std::isfinite(e->since) ? e->since : now;
    }
    rows.push_back(u);
    out.rows.push_back(a.robot);
  }
  return rows;
}

/// Φ greedy on out.uem with W applied lazily. The greedy needs column j only for the rows still
/// free, and W only lowers a cell, so the cell without W bounds it: W (most of a cell's cost) is
/// applied only to the cells that can still win their column. The assignment is the one of the
/// fully corrected UEM. A striker chosen beforehand wins the striker's column (column 0)
/// whatever its utility.
void assign_greedy(const std::vector<UemAgent>& rows, std::span<const AsymmetricSite> obstacles,
                   const UtilityParams& utility, std::optional<RobotId> striker,
                   TeamAssignment& out) {
  VoronoiCellCorrection correction(rows, out.columns, obstacles, utility);
  std::size_t forced = rows.size();
  if (striker && !out.columns.empty() && out.columns[0].role == Role::striker) {
    const auto it = std::find(out.rows.begin(), out.rows.end(), *striker);
    if (it != out.rows.end()) forced = static_cast<std::size_t>(it - out.rows.begin());
  }
  constexpr double kForced = 1e9;
  const auto is_forced = [&](std::size_t i, std::size_t j) { return j == 0 && i == forced; };
  out.assignment = assign_priority_greedy(
      rows.size(), out.columns.size(),
      [&](std::size_t i, std::size_t j) {
        double& cell = out.uem(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        cell = correction.corrected(cell, i, j);  // the UEM holds the corrected cell anyway
        return is_forced(i, j) ? kForced : cell;
      },
      // Column j's bounds are all read before any of its cells is corrected.
      [&](std::size_t i, std::size_t j) {
        if (is_forced(i, j)) return kForced;
        return out.uem(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      });
  if (forced < rows.size()) {  // the total of the cells as they stand, not of kForced
    out.assignment.total = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const int c = out.assignment.task_of_agent[i];
      if (c >= 0) out.assignment.total += out.uem(static_cast<Eigen::Index>(i), c);
    }
  }
}

/// Every robot's assignment (the goalie's task, its column's role and target, or none) and the
/// persistence state of the next step.
void write_agents(const std::vector<AgentState>& team, RobotId goalie,
                  const PersistenceState& previous, double now, TeamAssignment& out) {
  out.persistence.entries.reserve(team.size());
  out.agents.reserve(team.size());
  for (const AgentState& a : team) {
    AgentAssignment r;
    r.robot = a.robot;
    r.available = available(a);
    r.target = a.pose.position;
    if (r.available && a.robot == goalie) {
      r.role = Role::goalie;
      r.target = out.tasks[0].target;
      r.task = 0;
    } else if (r.available) {
      const auto row = static_cast<std::size_t>(
          std::find(out.rows.begin(), out.rows.end(), a.robot) - out.rows.begin());
      const int col = out.assignment.task_of_agent[row];
      if (col >= 0) {
        const auto c = static_cast<std::size_t>(col);
        r.role = out.columns[c].role;
        r.target = out.columns[c].target;
        r.task = static_cast<int>(out.selected[c]);
      }
    }
    if (r.role) {
      const PersistenceEntry* e = previous.find(a.robot);
      const double since = (e && e->role == *r.role && std::isfinite(e->since)) ? e->since : now;
      out.persistence.entries.push_back({a.robot, *r.role, since});
    }
    out.agents.push_back(r);
  }
}

}  // namespace

TeamAssignment coordinate(const DistributedWorldModel& dwm, std::span<const Vec2> nodes,
                          std::span<const AsymmetricSite> obstacles,
                          const CoordinationParams& params, const PersistenceState& previous,
                          double now, Method method, std::optional<RobotId> striker) {
  validate(params);
  check_finite_inputs(dwm, obstacles, now);
  const std::vector<AgentState> team = sorted_team(dwm);

  TeamAssignment out;
  out.context = select_context(dwm, params.context);
  const ContextProfile& profile = params.profiles.of(out.context);
  out.tasks = make_tasks(dwm, out.context, profile, params.field, params.tasks);
  // tasks[0] is the goalie task; the rest are the field tasks in rank order.
  const std::span<const Task> field_tasks = std::span<const Task>(out.tasks).subspan(1);
  const std::vector<UemAgent> rows = uem_rows(team, params.goalie_robot, previous, now, out);

  const TaskSelection selection = select_tasks(field_tasks, rows.size(), nodes, params.filter);
  out.columns = refine_targets(field_tasks, selection, nodes, params.filter, params.field,
                               params.tasks.field_margin);
  out.selected.reserve(selection.columns.size());
  for (std::size_t c : selection.columns) out.selected.push_back(c + 1);

  out.uem = build_uem(rows, out.columns, profile.weights, params.utility, now);
  if (method == Method::optimal) {
    apply_voronoi_correction(out.uem, rows, out.columns, obstacles, params.utility);
    out.assignment = assign_optimal(out.uem);
  } else {
    assign_greedy(rows, obstacles, params.utility, striker, out);
  }
  write_agents(team, params.goalie_robot, previous, now, out);
  return out;
}

}  // namespace tacit

#pragma once
// The Utility Estimation Matrix (UEM) and its V-based filtering and refinement.
//
// UEM entry for agent i (pose p_i, heading θ_i) and task j (target t_j, role ρ_j), before the
// Voronoi correction:
//
//   U(i,j) = w_d / (1 + |t_j − p_i| / d0)                          walking distance
//          + w_a · (1 + cos φ_ij) / 2                              heading alignment
//          + w_p · γ^max(0, now − since_i)   if agent i holds ρ_j  persistence (SPQR)
//
// with φ_ij the angle between the agent's heading and the direction to t_j (φ = 0 when the agent
// stands on the target, |t_j − p_i| < 1 mm), γ = persistence_decay (0.9 per second, SPQR),
// since_i the time the agent got its current role, and (w_d, w_a, w_p) the active context's
// UtilityWeights. Every term is >= 0, so U >= 0.
//
// Filtering N of M with V's nodes (select_tasks), rule:
//   1. at most one task per role; n' = min(N, number of distinct roles) columns are kept;
//   2. the primary tasks of the first `mandatory_field_roles` roles in priority order are always
//      kept (default 1: the striker; the goalie is never a column, see roles.hpp);
//   3. without nodes, the remaining slots take the primary tasks of the next roles in priority
//      order (= the N highest-priority roles);
//   4. with nodes, the remaining candidates are ordered by the distance of their target to the
//      nearest node (ties: lower rank) and taken in that order if their role is still free and
//      their target is at least `min_separation` from every kept target ("compatible"); if slots
//      remain, a second pass in the same order ignores the separation;
//   5. kept columns are returned in rank (priority) order.
// Refinement (refine_targets): each kept non-mandatory target moves toward its nearest node by at
// most `max_offset` (offset_toward, never overshooting), then is clamped into the field.
// Voronoi correction (apply_voronoi_correction): with the paper's
//   W(v) = Σ_j (1 + cos θ_j(v)) · e^(−α·|o_j − v|)
// averaged over the K = path_samples points p_i + (t_j − p_i)·k/K, k = 1..K, of the straight
// path from agent i to the (refined) target j (the target itself included, the start excluded):
//   U(i,j) ← max(0, U(i,j) − w_W · mean_k W(path_k)).
// Paths through obstacles' areas of interest lose utility, so Φ prefers switches that avoid them.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "tacit/core/assignment.hpp"
#include "tacit/core/asymmetric_site.hpp"
#include "tacit/core/context.hpp"
#include "tacit/core/field.hpp"
#include "tacit/core/tasks.hpp"
#include "tacit/core/voronoi_correction.hpp"

namespace tacit {

struct UtilityParams {
  double distance_scale = 1.0;     ///< d0 (m): distance at which the distance term halves
  double persistence_decay = 0.9;  ///< γ per second, in (0, 1]
  double correction_weight = 0.3;  ///< w_W, >= 0 (0 disables the W correction)
  double correction_alpha = 1.0;   ///< α (1/m) of W
  int path_samples = 5;            ///< K >= 1
};

struct FilterParams {
  int mandatory_field_roles = 1;  ///< leading field roles always kept (>= 0)
  double min_separation = 0.5;    ///< m between kept targets in the first pass
  double max_offset = 0.5;        ///< m: maximum refinement step toward the nearest node
  bool refine_mandatory = false;  ///< mandatory tasks are ball-bound: not offset by default
};

/// Throw std::invalid_argument on a non-finite or out-of-range value (see field comments).
void validate(const UtilityParams& params);
void validate(const FilterParams& params);

/// One UEM row: an agent as the coordinator sees it, with the role it holds (persistence).
struct UemAgent {
  RobotId robot = 0;
  Pose2 pose;
  std::optional<Role> held_role;  ///< role it currently holds, if any
  double held_since = 0.0;        ///< match time it got held_role (s)
};

/// U(i,j) of the file comment, without W. Precondition: finite pose and target (not checked
/// here; build_uem checks).
double utility(const UemAgent& agent, const Task& task, const UtilityWeights& weights,
               const UtilityParams& params, double now);

/// The N×M UEM (rows = agents in the given order, columns = tasks in the given order).
/// Throws std::invalid_argument if an agent pose or task target is not finite or `now` is not.
UtilityMatrix build_uem(std::span<const UemAgent> agents, std::span<const Task> tasks,
                        const UtilityWeights& weights, const UtilityParams& params, double now);

/// Mean of W over the K path samples from `from` to `to` (see file comment). Throws
/// std::invalid_argument on a non-finite end, obstacle or α (with obstacles).
double path_correction(Vec2 from, Vec2 to, std::span<const AsymmetricSite> obstacles,
                       const UtilityParams& params);

namespace detail {
/// W at the last sample of the paths to one task: every path to task j ends at (nearly always
/// exactly) the same point, so W there is computed once per column.
struct PathEndMemo {
  bool valid = false;
  Vec2 v;
  double w = 0.0;
};
}  // namespace detail

/// The W correction of single UEM cells, for a Φ that reads only some of them (the priority
/// greedy reads column j for the rows still free: 21 of 36 cells for 6 agents, and W is most of
/// the cost of a cell). The constructor checks the inputs as apply_voronoi_correction does and
/// prepares the sites once; the spans must outlive the object. corrected(u, i, j) returns
/// max(0, u − w_W·path_correction(p_i, t_j)) for u = U(i,j), bit-identical to the cell
/// apply_voronoi_correction gives, in any order of calls (W at the task target is kept per
/// column). Returns u itself without obstacles or with w_W = 0. Not thread-safe.
class VoronoiCellCorrection {
 public:
  /// Throws std::invalid_argument on a non-finite obstacle, agent position, task target or α
  /// (only with obstacles and w_W > 0, as apply_voronoi_correction).
  VoronoiCellCorrection(std::span<const UemAgent> agents, std::span<const Task> tasks,
                        std::span<const AsymmetricSite> obstacles, const UtilityParams& params);
  /// Precondition: i < agents.size(), j < tasks.size() (not checked: the hot path).
  double corrected(double u, std::size_t i, std::size_t j);

 private:
  std::span<const UemAgent> agents_;
  std::span<const Task> tasks_;
  UtilityParams params_;
  bool active_ = false;
  VoronoiSites sites_;
  std::vector<detail::PathEndMemo> memo_;  ///< per column
};

/// U(i,j) ← max(0, U(i,j) − w_W·path_correction(p_i, t_j)). Sizes must match (rows = agents,
/// cols = tasks), else std::invalid_argument. No-op for no obstacles or w_W = 0. Cost: the sites
/// are prepared once (VoronoiSites) and W at a path's end, the task target, once per column;
/// every cell is bit-identical to path_correction(p_i, t_j) (tests/core_coordination/test_uem.cpp).
/// Implemented with VoronoiCellCorrection.
void apply_voronoi_correction(UtilityMatrix& uem, std::span<const UemAgent> agents,
                              std::span<const Task> tasks,
                              std::span<const AsymmetricSite> obstacles,
                              const UtilityParams& params);

/// Result of the N-of-M filter.
struct TaskSelection {
  std::vector<std::size_t> columns;   ///< indices into the input tasks, ascending rank
  std::vector<bool> mandatory;        ///< per column
  std::vector<double> node_distance;  ///< per column: |target − nearest node|; +inf without nodes
};

/// The N-of-M filter (rule in the file comment). `tasks` must be in rank order (as make_tasks
/// gives them) and should not contain the goalie task (the goalie is not auctioned; a goalie
/// task in the input is skipped). Throws std::invalid_argument if a node is not finite.
TaskSelection select_tasks(std::span<const Task> tasks, std::size_t n, std::span<const Vec2> nodes,
                           const FilterParams& params);

/// The kept tasks with targets refined toward their nearest node (file comment), clamped into
/// the field shrunk by `field_margin`. Without nodes the targets are unchanged.
std::vector<Task> refine_targets(std::span<const Task> tasks, const TaskSelection& selection,
                                 std::span<const Vec2> nodes, const FilterParams& params,
                                 const FieldDimensions& field, double field_margin);

}  // namespace tacit

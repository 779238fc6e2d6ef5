#pragma once
// Φ(UEM, tasks) → <r_i, τ_j>: solving the utility estimation matrix (UEM) for one task per agent.
//
// Rows of the matrix are agents, columns are tasks in priority order (column 0 = highest
// priority). Entries are non-negative finite utilities ("how well agent i performs task j").
// Two solvers:
//  - assign_priority_greedy: the paper's "simplified Hungarian" (SPQR): columns in priority order,
//    each to the best still-free agent.
//  - assign_optimal: Kuhn–Munkres (Hungarian, O(k³), k = max(rows, cols)) maximising the total.
// Both are rectangular-safe and assign exactly min(rows, cols) pairs: every task gets an agent
// when rows >= cols, every agent gets a task when rows <= cols.
#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace tacit {

/// The UEM: rows = agents, columns = tasks in priority order. Entries must be finite and >= 0.
using UtilityMatrix = Eigen::MatrixXd;

/// Builds a UtilityMatrix from nested rows (e.g. parsed JSON). An empty outer vector gives 0×0;
/// a matrix with rows of length 0 gives rows×0.
/// Throws std::invalid_argument if the rows have different lengths or an entry is not finite
/// or negative (same check as validate_utility_matrix).
UtilityMatrix make_utility_matrix(const std::vector<std::vector<double>>& rows);

/// Checks every entry of `m`. Throws std::invalid_argument naming the first offending entry
/// ("utility(1,2) is NaN" / "... is negative (-0.5)" / "... is infinite") in row-major order.
void validate_utility_matrix(const UtilityMatrix& m);

/// Result of Φ. task_of_agent[i] is the column given to row i, or -1 if row i got none.
struct Assignment {
  std::vector<int> task_of_agent;
  double total = 0.0;  ///< Σ utility over the assigned pairs, summed in row order

  /// Row holding column `task`, or -1 if nobody holds it.
  int agent_of_task(int task) const;
  bool operator==(const Assignment&) const = default;
};

/// The paper's priority-greedy auction. For column j = 0, 1, … (priority order) it gives j to the
/// unassigned row with the highest utility; ties go to the lower row index (rows are agents in
/// ascending robot id in tacit, so ties go to the lower robot id). Stops when rows or columns run
/// out. O(rows·cols).
/// Throws std::invalid_argument on NaN, infinite or negative entries.
Assignment assign_priority_greedy(const UtilityMatrix& utility);

/// The same auction over a rows × cols UEM whose entries are computed on demand, with an upper
/// bound per entry that is cheap (coordinate: the utility before the W correction, which only
/// lowers it). Per column, the free rows are visited by descending bound (ties: lower row first),
/// and utility(i, j) is called only while row i could still win the column: its bound is above
/// the best utility found so far, or equal to it with a lower row than the best's. So each entry
/// is read at most once, and the result (total included) equals assign_priority_greedy on the
/// matrix of the utilities, provided bound(i, j) >= utility(i, j) for every entry (not checked:
/// computing utility everywhere is what this avoids).
/// Throws std::invalid_argument, naming the entry as validate_utility_matrix does, when a value
/// read (bound or utility) is NaN, infinite or negative.
Assignment assign_priority_greedy(std::size_t rows, std::size_t cols,
                                  const std::function<double(std::size_t, std::size_t)>& utility,
                                  const std::function<double(std::size_t, std::size_t)>& bound);

/// Maximum-total-utility assignment (Kuhn–Munkres on the matrix padded to a square with zeros).
/// Among all optimal assignments (ties within 1e-9·(1 + max entry) per entry) it returns the
/// lexicographically smallest task_of_agent vector, where "no task" (-1) compares as larger than
/// every task index — i.e. ties prefer giving the lower row the lower column, and prefer lower
/// rows over higher ones to receive a task. The tie-break uses the optimal dual potentials: only
/// tight edges (zero reduced cost) can appear in an optimal solution, and the lexicographically
/// smallest perfect matching of the tight subgraph is found by alternating-path re-routing.
/// Throws std::invalid_argument on NaN, infinite or negative entries.
Assignment assign_optimal(const UtilityMatrix& utility);

/// Σ utility(i, task_of_agent[i]) over assigned rows, in row order. Throws std::invalid_argument
/// if the vector length differs from rows() or an index is out of range or used twice.
double assignment_total(const UtilityMatrix& utility, const std::vector<int>& task_of_agent);

}  // namespace tacit

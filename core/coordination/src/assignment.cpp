#include "tacit/core/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tacit {
namespace {

std::string entry_name(Eigen::Index i, Eigen::Index j) {
  std::ostringstream s;
  s << "utility(" << i << "," << j << ")";
  return s.str();
}

/// Throws std::invalid_argument naming entry (i, j) if x is NaN, infinite or negative.
void check_entry(double x, Eigen::Index i, Eigen::Index j) {
  if (std::isnan(x)) throw std::invalid_argument(entry_name(i, j) + " is NaN");
  if (std::isinf(x)) throw std::invalid_argument(entry_name(i, j) + " is infinite");
  if (x < 0.0) {
    std::ostringstream s;
    s << entry_name(i, j) << " is negative (" << x << "); utilities must be >= 0";
    throw std::invalid_argument(s.str());
  }
}

/// Square working problem for Kuhn–Munkres: cost(i, j) = max_u − u(i, j) on the real block, and
/// max_u (i.e. utility 0) on the padding. Minimising cost maximises utility.
struct Square {
  std::size_t k = 0;
  std::vector<double> cost;  // k×k, row-major
  double at(std::size_t i, std::size_t j) const { return cost[i * k + j]; }
};

Square make_square(const UtilityMatrix& u, double max_u) {
  Square s;
  s.k = static_cast<std::size_t>(std::max(u.rows(), u.cols()));
  s.cost.assign(s.k * s.k, max_u);
  for (Eigen::Index i = 0; i < u.rows(); ++i) {
    for (Eigen::Index j = 0; j < u.cols(); ++j) {
      s.cost[static_cast<std::size_t>(i) * s.k + static_cast<std::size_t>(j)] = max_u - u(i, j);
    }
  }
  return s;
}

/// Kuhn–Munkres with potentials (shortest augmenting paths, O(k³)). On return row_of_col[j] is
/// the row matched to column j, and the duals satisfy cost(i,j) − row_pot[i] − col_pot[j] >= 0
/// with equality on matched pairs (up to rounding).
void hungarian(const Square& s, std::vector<std::size_t>& row_of_col, std::vector<double>& row_pot,
               std::vector<double>& col_pot) {
  const std::size_t k = s.k;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based with a virtual column 0, as in the classic formulation.
  std::vector<double> u(k + 1, 0.0), v(k + 1, 0.0);
  std::vector<std::size_t> p(k + 1, 0), way(k + 1, 0);
  for (std::size_t i = 1; i <= k; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(k + 1, kInf);
    std::vector<char> used(k + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= k; ++j) {
        if (used[j]) continue;
        const double cur = s.at(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= k; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  row_of_col.assign(k, 0);
  row_pot.assign(k, 0.0);
  col_pot.assign(k, 0.0);
  for (std::size_t j = 1; j <= k; ++j) row_of_col[j - 1] = p[j] - 1;
  for (std::size_t i = 1; i <= k; ++i) row_pot[i - 1] = u[i];
  for (std::size_t j = 1; j <= k; ++j) col_pot[j - 1] = v[j];
}

/// Lexicographically smallest perfect matching of the tight subgraph, starting from a perfect
/// matching (col_of_row) that uses tight edges only. Rows are fixed one after another; for row r
/// the columns are tried in increasing order and the first one that still admits a perfect
/// matching of the unfixed rows (found by re-routing along an alternating path) is kept.
class LexMatcher {
 public:
  LexMatcher(std::size_t k, std::vector<std::vector<std::size_t>> tight,
             std::vector<std::size_t> col_of_row)
      : k_(k),
        tight_(std::move(tight)),
        col_of_row_(std::move(col_of_row)),
        row_of_col_(k),
        fixed_(k, 0) {
    for (std::size_t r = 0; r < k_; ++r) row_of_col_[col_of_row_[r]] = r;
  }

  std::vector<std::size_t> solve(std::size_t rows_to_fix) {
    for (std::size_t r = 0; r < rows_to_fix; ++r) {
      for (std::size_t c : tight_[r]) {  // ascending column order
        if (c == col_of_row_[r]) break;  // current column is feasible by construction
        const std::size_t owner = row_of_col_[c];
        if (fixed_[owner]) continue;
        if (try_take(r, c)) break;
      }
      fixed_[r] = 1;
    }
    return col_of_row_;
  }

 private:
  /// Gives column c to row r (both unfixed); the row that owned c must find another column via
  /// an alternating path among unfixed rows; r's old column is the one freed. Reverts on failure.
  bool try_take(std::size_t r, std::size_t c) {
    const std::vector<std::size_t> saved_cr = col_of_row_, saved_rc = row_of_col_;
    const std::size_t owner = row_of_col_[c];
    const std::size_t freed = col_of_row_[r];
    col_of_row_[r] = c;
    row_of_col_[c] = r;
    fixed_[r] = 1;  // r must keep c while the owner re-routes
    free_col_ = freed;
    seen_.assign(k_, 0);
    seen_[c] = 1;
    const bool ok = augment(owner);
    fixed_[r] = 0;
    if (!ok) {
      col_of_row_ = saved_cr;
      row_of_col_ = saved_rc;
    }
    return ok;
  }

  /// Finds a tight column for `row` (currently without a column), displacing unfixed rows
  /// recursively; succeeds when it reaches the free column.
  bool augment(std::size_t row) {
    for (std::size_t c : tight_[row]) {
      if (seen_[c]) continue;
      seen_[c] = 1;
      if (c == free_col_) {
        col_of_row_[row] = c;
        row_of_col_[c] = row;
        return true;
      }
      const std::size_t other = row_of_col_[c];
      if (fixed_[other]) continue;
      if (augment(other)) {
        col_of_row_[row] = c;
        row_of_col_[c] = row;
        return true;
      }
    }
    return false;
  }

  std::size_t k_;
  std::vector<std::vector<std::size_t>> tight_;
  std::vector<std::size_t> col_of_row_, row_of_col_;
  std::vector<char> fixed_, seen_;
  std::size_t free_col_ = 0;
};

}  // namespace

void validate_utility_matrix(const UtilityMatrix& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) check_entry(m(i, j), i, j);
  }
}

UtilityMatrix make_utility_matrix(const std::vector<std::vector<double>>& rows) {
  const std::size_t n = rows.size();
  const std::size_t m = n == 0 ? 0 : rows.front().size();
  UtilityMatrix u(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m));
  for (std::size_t i = 0; i < n; ++i) {
    if (rows[i].size() != m) {
      std::ostringstream s;
      s << "utility row " << i << " has " << rows[i].size() << " entries, row 0 has " << m;
      throw std::invalid_argument(s.str());
    }
    for (std::size_t j = 0; j < m; ++j) {
      u(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  validate_utility_matrix(u);
  return u;
}

int Assignment::agent_of_task(int task) const {
  for (std::size_t i = 0; i < task_of_agent.size(); ++i) {
    if (task_of_agent[i] == task && task >= 0) return static_cast<int>(i);
  }
  return -1;
}

double assignment_total(const UtilityMatrix& utility, const std::vector<int>& task_of_agent) {
  if (static_cast<Eigen::Index>(task_of_agent.size()) != utility.rows()) {
    throw std::invalid_argument("assignment_total: task_of_agent size differs from rows");
  }
  std::vector<char> used(static_cast<std::size_t>(utility.cols()), 0);
  double total = 0.0;
  for (std::size_t i = 0; i < task_of_agent.size(); ++i) {
    const int j = task_of_agent[i];
    if (j < 0) continue;
    if (j >= utility.cols()) throw std::invalid_argument("assignment_total: task out of range");
    if (used[static_cast<std::size_t>(j)]) {
      throw std::invalid_argument("assignment_total: task assigned twice");
    }
    used[static_cast<std::size_t>(j)] = 1;
    total += utility(static_cast<Eigen::Index>(i), j);
  }
  return total;
}

Assignment assign_priority_greedy(const UtilityMatrix& utility) {
  validate_utility_matrix(utility);
  const auto entry = [&utility](std::size_t i, std::size_t j) {
    return utility(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  };
  // Every entry is its own bound: the auction reads the entries that can win.
  return assign_priority_greedy(static_cast<std::size_t>(utility.rows()),
                                static_cast<std::size_t>(utility.cols()), entry, entry);
}

Assignment assign_priority_greedy(std::size_t rows, std::size_t cols,
                                  const std::function<double(std::size_t, std::size_t)>& utility,
                                  const std::function<double(std::size_t, std::size_t)>& bound) {
  Assignment a;
  a.task_of_agent.assign(rows, -1);
  std::vector<double> held(rows, 0.0);  // the utility of each row's assigned entry
  std::vector<char> taken(rows, 0);
  struct Candidate {
    double bound;
    std::size_t row;
  };
  std::vector<Candidate> order;
  order.reserve(rows);
  std::size_t free_rows = rows;
  for (std::size_t j = 0; j < cols && free_rows > 0; ++j) {
    order.clear();
    for (std::size_t i = 0; i < rows; ++i) {
      if (taken[i]) continue;
      const double b = bound(i, j);
      check_entry(b, static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      order.push_back({b, i});
    }
    std::sort(order.begin(), order.end(), [](const Candidate& x, const Candidate& y) {
      return x.bound > y.bound || (x.bound == y.bound && x.row < y.row);
    });
    // The winner is the highest utility, the lowest row among equals (as the matrix form). A row
    // whose bound is below the best so far, or equal with a higher row, cannot beat it; nor can
    // any row after it in this order.
    std::size_t best = rows;
    double best_u = 0.0;
    for (const Candidate& c : order) {
      if (best != rows && (c.bound < best_u || (c.bound == best_u && c.row > best))) break;
      const double u = utility(c.row, j);
      check_entry(u, static_cast<Eigen::Index>(c.row), static_cast<Eigen::Index>(j));
      if (best == rows || u > best_u || (u == best_u && c.row < best)) best = c.row, best_u = u;
    }
    taken[best] = 1;
    a.task_of_agent[best] = static_cast<int>(j);
    held[best] = best_u;
    --free_rows;
  }
  // Σ over the assigned rows in row order, as assignment_total sums.
  for (std::size_t i = 0; i < rows; ++i) {
    if (a.task_of_agent[i] >= 0) a.total += held[i];
  }
  return a;
}

Assignment assign_optimal(const UtilityMatrix& utility) {
  validate_utility_matrix(utility);
  const auto n = static_cast<std::size_t>(utility.rows());
  const auto m = static_cast<std::size_t>(utility.cols());
  Assignment a;
  a.task_of_agent.assign(n, -1);
  if (n == 0 || m == 0) return a;

  const double max_u = utility.maxCoeff();
  const Square sq = make_square(utility, max_u);
  std::vector<std::size_t> row_of_col;
  std::vector<double> row_pot, col_pot;
  hungarian(sq, row_of_col, row_pot, col_pot);

  const std::size_t k = sq.k;
  std::vector<std::size_t> col_of_row(k);
  for (std::size_t j = 0; j < k; ++j) col_of_row[row_of_col[j]] = j;

  // Tight edges: reduced cost within tolerance. Matched edges are tight by construction; make
  // sure rounding never drops them so the start matching is valid in the tight graph.
  const double eps = 1e-9 * (1.0 + max_u);
  std::vector<std::vector<std::size_t>> tight(k);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      const double reduced = sq.at(i, j) - row_pot[i] - col_pot[j];
      if (std::abs(reduced) <= eps || col_of_row[i] == j) tight[i].push_back(j);
    }
  }
  LexMatcher lex(k, std::move(tight), std::move(col_of_row));
  const std::vector<std::size_t> best = lex.solve(n);
  for (std::size_t i = 0; i < n; ++i) {
    a.task_of_agent[i] = best[i] < m ? static_cast<int>(best[i]) : -1;
  }
  a.total = assignment_total(utility, a.task_of_agent);
  return a;
}

}  // namespace tacit

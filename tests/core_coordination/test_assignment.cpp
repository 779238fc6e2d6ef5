// Φ: priority greedy (the paper's method) and the Hungarian solver, against hand-computed
// matrices and a brute force over random small matrices.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tacit/core/assignment.hpp"

using tacit::assign_optimal;
using tacit::assign_priority_greedy;
using tacit::Assignment;
using tacit::make_utility_matrix;
using tacit::UtilityMatrix;

namespace {

struct Brute {
  double best = -1.0;
  std::vector<int> best_vec;
};

/// Key for "lexicographically smallest, -1 larger than every task".
std::vector<int> lex_key(const std::vector<int>& v, int m) {
  std::vector<int> k = v;
  for (int& x : k) {
    if (x < 0) x = m;
  }
  return k;
}

/// Enumerates every assignment of exactly min(n, m) pairs; keeps the maximum total and, among
/// those with the same total (exact equality — the tests use values whose sums are exact, or
/// continuous values where ties have probability 0), the lexicographically smallest vector.
void brute(const UtilityMatrix& u, std::size_t row, std::vector<int>& cur, std::vector<char>& used,
           int unassigned_left, double total, Brute& out) {
  const int n = static_cast<int>(u.rows()), m = static_cast<int>(u.cols());
  if (row == static_cast<std::size_t>(n)) {
    if (unassigned_left != 0) return;
    if (total > out.best || (total == out.best && lex_key(cur, m) < lex_key(out.best_vec, m))) {
      out.best = total;
      out.best_vec = cur;
    }
    return;
  }
  for (int j = 0; j < m; ++j) {
    if (used[static_cast<std::size_t>(j)]) continue;
    used[static_cast<std::size_t>(j)] = 1;
    cur[row] = j;
    brute(u, row + 1, cur, used, unassigned_left, total + u(static_cast<Eigen::Index>(row), j),
          out);
    used[static_cast<std::size_t>(j)] = 0;
  }
  if (unassigned_left > 0) {
    cur[row] = -1;
    brute(u, row + 1, cur, used, unassigned_left - 1, total, out);
  }
  cur[row] = -1;
}

Brute brute_force(const UtilityMatrix& u) {
  Brute b;
  const int n = static_cast<int>(u.rows()), m = static_cast<int>(u.cols());
  std::vector<int> cur(static_cast<std::size_t>(n), -1);
  std::vector<char> used(static_cast<std::size_t>(m), 0);
  b.best_vec.assign(static_cast<std::size_t>(n), -1);
  brute(u, 0, cur, used, std::max(0, n - m), 0.0, b);
  if (n == 0 || m == 0) b.best = 0.0;
  return b;
}

/// Uniform double in [0,1) from raw 64-bit output (the raw std::mt19937_64 sequence is fixed by
/// the standard, unlike its distributions).
double unit(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

UtilityMatrix random_matrix(std::mt19937_64& g, int n, int m, bool integer) {
  UtilityMatrix u(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) u(i, j) = integer ? static_cast<double>(g() % 4) : 10.0 * unit(g);
  }
  return u;
}

}  // namespace

TEST_CASE("greedy follows priority order and differs from the optimum on a hand case") {
  // Column 0 (highest priority) goes to row 0 (10 > 9); row 1 is left with column 1 (1).
  // The optimum swaps them: 9 + 9 = 18 > 10 + 1 = 11.
  const UtilityMatrix u = make_utility_matrix({{10.0, 9.0}, {9.0, 1.0}});
  const Assignment g = assign_priority_greedy(u);
  CHECK(g.task_of_agent == std::vector<int>{0, 1});
  CHECK(g.total == 11.0);
  const Assignment o = assign_optimal(u);
  CHECK(o.task_of_agent == std::vector<int>{1, 0});
  CHECK(o.total == 18.0);
}

TEST_CASE("greedy hand-computed 3x3 with priorities") {
  // col 0: best row 2 (0.9); col 1: rows 0,1 left, best row 1 (0.8); col 2: row 0.
  const UtilityMatrix u = make_utility_matrix({{0.5, 0.7, 0.1}, {0.6, 0.8, 0.9}, {0.9, 0.95, 0.2}});
  const Assignment g = assign_priority_greedy(u);
  CHECK(g.task_of_agent == std::vector<int>{2, 1, 0});
  CHECK(g.total == Approx(0.1 + 0.8 + 0.9));
  CHECK(g.agent_of_task(0) == 2);
  CHECK(g.agent_of_task(1) == 1);
  CHECK(g.agent_of_task(2) == 0);
  CHECK(g.agent_of_task(3) == -1);
  CHECK(g.agent_of_task(-1) == -1);
}

TEST_CASE("greedy breaks ties toward the lower row") {
  const UtilityMatrix u = make_utility_matrix({{5.0, 1.0}, {5.0, 2.0}, {5.0, 2.0}});
  const Assignment g = assign_priority_greedy(u);
  CHECK(g.task_of_agent == std::vector<int>{0, 1, -1});
  CHECK(g.total == 7.0);
  const UtilityMatrix z = UtilityMatrix::Zero(3, 3);
  CHECK(assign_priority_greedy(z).task_of_agent == std::vector<int>{0, 1, 2});
}

TEST_CASE("greedy is rectangular-safe") {
  SECTION("more tasks than agents: the highest-priority columns are taken") {
    const UtilityMatrix u = make_utility_matrix({{1.0, 5.0, 9.0, 9.0}});
    const Assignment g = assign_priority_greedy(u);
    CHECK(g.task_of_agent == std::vector<int>{0});
    CHECK(g.total == 1.0);
  }
  SECTION("more agents than tasks: extra agents get -1") {
    const UtilityMatrix u = make_utility_matrix({{1.0}, {3.0}, {2.0}});
    CHECK(assign_priority_greedy(u).task_of_agent == std::vector<int>{-1, 0, -1});
  }
  SECTION("empty shapes") {
    CHECK(assign_priority_greedy(UtilityMatrix(0, 0)).task_of_agent.empty());
    CHECK(assign_priority_greedy(UtilityMatrix(0, 3)).task_of_agent.empty());
    CHECK(assign_priority_greedy(UtilityMatrix::Zero(2, 0)).task_of_agent ==
          std::vector<int>{-1, -1});
    CHECK(assign_optimal(UtilityMatrix(0, 0)).total == 0.0);
    CHECK(assign_optimal(UtilityMatrix::Zero(2, 0)).task_of_agent == std::vector<int>{-1, -1});
  }
}

TEST_CASE("greedy with bounds reads each entry at most once and equals the matrix form") {
  std::mt19937_64 g(77);
  std::uniform_real_distribution<double> value(0.0, 4.0);
  std::size_t reads_total = 0, entries_total = 0;
  for (int rep = 0; rep < 300; ++rep) {
    const auto n = static_cast<std::size_t>(g() % 8), m = static_cast<std::size_t>(g() % 8);
    // bound = u + a non-negative slack; coarse values (every third matrix) make ties frequent.
    UtilityMatrix u(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m));
    UtilityMatrix b(u.rows(), u.cols());
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      for (Eigen::Index j = 0; j < u.cols(); ++j) {
        const bool coarse = rep % 3 == 0;
        u(i, j) = coarse ? std::floor(value(g)) : value(g);
        const double slack = rep % 5 == 0 ? 0.0 : (coarse ? std::floor(value(g)) : value(g));
        b(i, j) = u(i, j) + slack;
      }
    }
    std::vector<int> reads(n * m, 0);
    const Assignment lazy = assign_priority_greedy(
        n, m,
        [&](std::size_t i, std::size_t j) {
          ++reads[i * m + j];
          return u(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        },
        [&](std::size_t i, std::size_t j) {
          return b(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        });
    const Assignment full = assign_priority_greedy(u);
    CHECK(lazy == full);
    for (std::size_t k = 0; k < reads.size(); ++k) CHECK(reads[k] <= 1);
    // Every assigned entry was read (the total sums them).
    for (std::size_t i = 0; i < n; ++i) {
      if (full.task_of_agent[i] >= 0) {
        CHECK(reads[i * m + static_cast<std::size_t>(full.task_of_agent[i])] == 1);
      }
    }
    for (int r : reads) reads_total += static_cast<std::size_t>(r);
    entries_total += n * m;
  }
  // The bounds prune: fewer reads than the rows-still-free scan (which reads > half).
  CHECK(reads_total < entries_total / 2);
}

TEST_CASE("greedy with bounds rejects a bad entry it reads, naming it") {
  // Row i is worth 1 + i everywhere (its bound too), except the bad entry (1,2), bounded by 9.
  auto with_bad = [](double bad) {
    return [bad](std::size_t i, std::size_t j) { return (i == 1 && j == 2) ? bad : 1.0 + i; };
  };
  auto bound = [](std::size_t i, std::size_t j) { return (i == 1 && j == 2) ? 9.0 : 1.0 + i; };
  // 3 × 3: row 2 takes column 0, row 1 column 1, so column 2 reads row 0 only.
  CHECK(assign_priority_greedy(3, 3, with_bad(-1.0), bound).task_of_agent ==
        std::vector<int>{2, 1, 0});
  // 4 × 3: rows 3 and 2 take columns 0 and 1; rows 0 and 1 are free at column 2, and (1,2) is
  // read first (highest bound).
  CHECK_THROWS_WITH(assign_priority_greedy(4, 3, with_bad(std::nan("")), bound),
                    "utility(1,2) is NaN");
  CHECK_THROWS_WITH(assign_priority_greedy(4, 3, with_bad(-0.5), bound),
                    Catch::Contains("utility(1,2) is negative"));
  // A bad bound is rejected too.
  auto bad_bound = [](std::size_t i, std::size_t j) {
    return (i == 0 && j == 0) ? std::numeric_limits<double>::infinity() : 1.0;
  };
  CHECK_THROWS_WITH(assign_priority_greedy(2, 2, with_bad(1.0), bad_bound),
                    "utility(0,0) is infinite");
}

TEST_CASE("Hungarian equals brute force on random small matrices / including rectangular") {
  std::mt19937_64 g(20240611);
  struct Shape {
    int n, m;
  };
  std::vector<Shape> shapes = {{3, 5}, {5, 3}, {1, 4}, {4, 1}, {0, 0}, {0, 3}, {3, 0}, {1, 1}};
  int cases = 0;
  for (int rep = 0; rep < 30; ++rep) {
    for (const Shape& s : shapes) {
      for (bool integer : {true, false}) {
        const UtilityMatrix u = random_matrix(g, s.n, s.m, integer);
        const Brute b = brute_force(u);
        const Assignment a = assign_optimal(u);
        INFO("shape " << s.n << "x" << s.m << " integer=" << integer << " rep " << rep);
        CHECK(a.total == Approx(b.best).margin(1e-9));
        CHECK(a.task_of_agent == b.best_vec);
        CHECK(assign_priority_greedy(u).total <= a.total + 1e-9);
        ++cases;
      }
    }
  }
  for (int rep = 0; rep < 120; ++rep) {
    const int n = 1 + static_cast<int>(g() % 6), m = 1 + static_cast<int>(g() % 6);
    const bool integer = rep % 2 == 0;
    const UtilityMatrix u = random_matrix(g, n, m, integer);
    const Brute b = brute_force(u);
    const Assignment a = assign_optimal(u);
    INFO("random shape " << n << "x" << m << " integer=" << integer << " rep " << rep);
    CHECK(a.total == Approx(b.best).margin(1e-9));
    CHECK(a.task_of_agent == b.best_vec);
    ++cases;
  }
  CHECK(cases >= 200);
}

TEST_CASE("Hungarian tie-break: lexicographically smallest / 'none' after every task") {
  // Every assignment of the all-equal matrix is optimal: identity is the smallest.
  CHECK(assign_optimal(UtilityMatrix::Constant(3, 3, 2.0)).task_of_agent ==
        std::vector<int>{0, 1, 2});
  // 3 agents, 1 task, equal utilities: the lowest row gets it.
  CHECK(assign_optimal(UtilityMatrix::Constant(3, 1, 1.0)).task_of_agent ==
        std::vector<int>{0, -1, -1});
  // Two optimal solutions of total 3: {0→0, 1→1} and {0→1, 1→0}; the first is smaller.
  const UtilityMatrix u = make_utility_matrix({{1.0, 2.0}, {1.0, 2.0}});
  CHECK(assign_optimal(u).task_of_agent == std::vector<int>{0, 1});
  // All-zero rectangular 2x4: rows take the first columns.
  CHECK(assign_optimal(UtilityMatrix::Zero(2, 4)).task_of_agent == std::vector<int>{0, 1});
}

TEST_CASE("Hungarian handles a larger matrix consistently with brute force (7x7 integer)") {
  std::mt19937_64 g(7);
  for (int rep = 0; rep < 5; ++rep) {
    const UtilityMatrix u = random_matrix(g, 7, 7, true);
    const Brute b = brute_force(u);
    const Assignment a = assign_optimal(u);
    CHECK(a.total == b.best);
    CHECK(a.task_of_agent == b.best_vec);
  }
}

TEST_CASE("invalid utilities are rejected with a clear message") {
  UtilityMatrix u = UtilityMatrix::Constant(2, 3, 1.0);
  u(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(assign_priority_greedy(u), "utility(1,2) is NaN");
  CHECK_THROWS_AS(assign_optimal(u), std::invalid_argument);
  u(1, 2) = -0.5;
  CHECK_THROWS_WITH(assign_optimal(u), Catch::Contains("utility(1,2) is negative"));
  u(1, 2) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(assign_optimal(u), "utility(1,2) is infinite");
  CHECK_THROWS_AS(make_utility_matrix({{1.0, 2.0}, {3.0}}), std::invalid_argument);
  CHECK_THROWS_AS(make_utility_matrix({{1.0, -2.0}}), std::invalid_argument);
  CHECK(make_utility_matrix({}).size() == 0);
}

TEST_CASE("assignment_total checks its input") {
  const UtilityMatrix u = make_utility_matrix({{1.0, 2.0}, {3.0, 4.0}});
  CHECK(tacit::assignment_total(u, {1, 0}) == 5.0);
  CHECK(tacit::assignment_total(u, {-1, 1}) == 4.0);
  CHECK_THROWS_AS(tacit::assignment_total(u, {0}), std::invalid_argument);
  CHECK_THROWS_AS(tacit::assignment_total(u, {0, 0}), std::invalid_argument);
  CHECK_THROWS_AS(tacit::assignment_total(u, {2, 0}), std::invalid_argument);
}

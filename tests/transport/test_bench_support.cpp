// The benchmark's statistics and the ChildProcess helper the multi-process tests rely on.
#include <catch2/catch.hpp>

#include "latency_stats.hpp"
#include "tacit/bench/child_process.hpp"

using namespace std::chrono_literals;
using tacit::ChildProcess;
using tacit::bench::percentile_sorted;
using tacit::bench::summarize;

TEST_CASE("percentiles are nearest-rank / exact on small samples") {
  const std::vector<std::int64_t> v{10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  CHECK(percentile_sorted(v, 0.5) == 50);
  CHECK(percentile_sorted(v, 0.99) == 100);
  CHECK(percentile_sorted(v, 0.0) == 10);
  CHECK(percentile_sorted(v, 1.0) == 100);
  CHECK(percentile_sorted(v, 0.91) == 100);
  CHECK(percentile_sorted(v, 0.9) == 90);
  CHECK(percentile_sorted(v, -3.0) == 10);
  CHECK(percentile_sorted({}, 0.5) == 0);

  std::vector<std::int64_t> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);  // unsorted on purpose
  const auto s = summarize(hundred);
  CHECK(s.count == 100);
  CHECK(s.min_ns == 1);
  CHECK(s.median_ns == 50);
  CHECK(s.p99_ns == 99);
  CHECK(s.max_ns == 100);
  CHECK(s.mean_ns == Approx(50.5));
  CHECK(summarize({}).count == 0);
}

TEST_CASE("ChildProcess: lines both ways / exit status / kill") {
  {
    ChildProcess p({"/bin/sh", "-c", "echo hello; read x; echo got $x; exit 3"});
    CHECK(p.read_line(5000ms) == std::optional<std::string>("hello"));
    REQUIRE(p.write_line("abc"));
    CHECK(p.wait_for_line("got ", 5000ms) == std::optional<std::string>("abc"));
    CHECK(p.wait_exit(5000ms) == std::optional<int>(3));
    CHECK_FALSE(p.read_line(100ms));    // EOF
    CHECK_FALSE(p.write_line("late"));  // child gone: an error, not SIGPIPE
  }
  {
    ChildProcess p({"/bin/sh", "-c", "exec sleep 30"});
    CHECK_FALSE(p.read_line(50ms));
    CHECK_FALSE(p.wait_exit(10ms));
    p.kill();
    CHECK(p.wait_exit(0ms) == std::optional<int>(128 + 9));
  }
  // The destructor ends a child that ignores EOF on stdin.
  { ChildProcess p({"/bin/sh", "-c", "trap '' TERM; exec sleep 30"}); }
  CHECK_THROWS_AS(ChildProcess({"/nonexistent/binary"}), std::runtime_error);
  CHECK_THROWS_AS(ChildProcess(std::vector<std::string>{}), std::runtime_error);
}

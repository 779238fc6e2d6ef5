// tacit-bench: benchmarks of tacit, one subcommand per area (see docs/performance.md).
// All command-line wiring lives in this file, the only one that includes CLI11 (a CLI11
// translation unit costs 10-20 s to compile here); the areas' code is in bench/<area>/.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "auth/auth_bench.hpp"
#include "core/core_bench.hpp"
#include "core/voronoi_once.hpp"
#include "transport/transport_bench.hpp"

namespace {

/// Path of this executable (the transport benchmark spawns itself as the pong).
std::string self_executable() {
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) throw std::runtime_error("cannot find my own executable (/proc/self/exe)");
  self[n] = '\0';
  return self;
}

/// Runs one subcommand's work: `exit_code` gets what `work` returns, or 1 after
/// "tacit-bench <name>: <what>" on stderr if it throws.
template <class Work>
void run_subcommand(const char* name, int& exit_code, Work&& work) {
  try {
    exit_code = work();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tacit-bench %s: %s\n", name, e.what());
    exit_code = 1;
  }
}

/// Prints a benchmark report as JSON or as its text table (report_json / format_report of its
/// area); returns 0.
template <class Report>
int print_report(const Report& report, bool json) {
  using namespace tacit::bench;
  std::fputs((json ? report_json(report).dump(2) + "\n" : format_report(report)).c_str(), stdout);
  return 0;
}

/// `transport` and the hidden `transport-pong`; `exit_code` receives the result of the one run.
void add_transport_commands(CLI::App& app, int& exit_code) {
  using namespace tacit::bench;
  auto opts = std::make_shared<TransportBenchOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "transport", "round trips of 128-byte samples to a pong process over a real transport");
  const std::vector<std::string> backends{"cyclonedds", "fastdds", "inproc"};
  cmd->add_option("--transport", opts->transport, "this process's backend")
      ->check(CLI::IsMember(backends));
  cmd->add_option("--peer-transport", opts->peer_transport, "the pong's backend (default: same)")
      ->check(CLI::IsMember(backends));
  cmd->add_option("--shaper", opts->shaper,
                  "netem shaper profile (YAML) for a second, shaped path in the same run");
  cmd->add_option("--samples", opts->samples, "measured round trips per path");
  cmd->add_option("--warmup", opts->warmup, "unmeasured round trips per path first");
  cmd->add_option("--blocks", opts->blocks, "the paths alternate in this many blocks");
  cmd->add_option("--window", opts->window, "samples in flight in the throughput phase");
  cmd->add_option("--size", opts->size, "payload bytes (max 128)");
  cmd->add_option("--domain", opts->domain, "DDS domain id");
  cmd->add_option("--seed", opts->seed, "shaper seed");
  cmd->add_option("--timeout-ms", opts->timeout_ms, "a slower round trip counts as lost");
  cmd->add_flag("--json", *json, "print JSON instead of the table");
  cmd->callback([opts, json, &exit_code] {
    run_subcommand("transport", exit_code, [&] {
      return print_report(run_transport_bench(*opts, self_executable()), *json);
    });
  });

  auto pong_transport = std::make_shared<std::string>("cyclonedds");
  auto pong_domain = std::make_shared<std::uint32_t>(99);
  auto pong_topics = std::make_shared<std::vector<std::string>>();
  CLI::App* pong = app.add_subcommand("transport-pong", "");
  pong->group("");  // hidden: spawned by `transport`
  pong->add_option("--transport", *pong_transport)->check(CLI::IsMember(backends));
  pong->add_option("--domain", *pong_domain);
  pong->add_option("--topic", *pong_topics)->required();
  pong->callback([pong_transport, pong_domain, pong_topics, &exit_code] {
    run_subcommand("transport-pong", exit_code,
                   [&] { return run_transport_pong(*pong_transport, *pong_domain, *pong_topics); });
  });
}

/// `core`: per-stage and whole-pipeline time per tick of the core (bench/core/).
void add_core_command(CLI::App& app, int& exit_code) {
  using namespace tacit::bench;
  auto opts = std::make_shared<CoreBenchOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "core", "time per tick of each core stage and of TeamAgent::tick, 7v7 to 100+100");
  cmd->add_option("--ticks", opts->ticks, "measured ticks per scene")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}));
  cmd->add_option("--seed", opts->seed, "seed of the scenes, the noise and the filters");
  cmd->add_option("--sizes", opts->sizes, "robots per team in each scene (default 7 20 50 100)")
      ->check(CLI::Range(2, 1000));
  auto markdown = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print JSON instead of the table");
  cmd->add_flag("--markdown", *markdown, "print Markdown tables (as in docs/performance.md)")
      ->excludes("--json");
  cmd->callback([opts, json, markdown, &exit_code] {
    run_subcommand("core", exit_code, [&] {
      const CoreBenchReport report = run_core_bench(*opts);
      if (!*markdown) return print_report(report, *json);
      std::fputs(format_markdown(report).c_str(), stdout);
      return 0;
    });
  });
}

/// `voronoi-once`: V once on one core scene, for callgrind and node comparisons (bench/core/).
void add_voronoi_once_command(CLI::App& app, int& exit_code) {
  using namespace tacit::bench;
  auto opts = std::make_shared<VoronoiOnceOptions>();
  auto nodes = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "voronoi-once", "point Voronoi and one ELVD mode once on a `core` scene (for callgrind)");
  cmd->add_option("--size", opts->size, "opponents of the scene (as a `core` size)")
      ->check(CLI::Range(2, 1000));
  cmd->add_option("--seed", opts->seed, "as `core --seed`");
  cmd->add_option("--mode", opts->mode, "ELVD mode")
      ->check(CLI::IsMember({"seeds", "traced", "certified"}));
  cmd->add_option("--repeat", opts->repeat, "run each diagram this many times (for perf record)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_flag("--nodes", *nodes, "also print every node and boundary node (%.17g)");
  cmd->callback([opts, nodes, &exit_code] {
    run_subcommand("voronoi-once", exit_code, [&] {
      const VoronoiOnceResult r = run_voronoi_once(*opts);
      std::printf("size %d seed %llu mode %s: pvd_nodes %zu elvd_nodes %zu boundary_nodes %zu%s\n",
                  opts->size, static_cast<unsigned long long>(opts->seed), opts->mode.c_str(),
                  r.pvd_nodes, r.elvd_nodes.size(), r.elvd_boundary_nodes.size(),
                  r.elvd_complete ? "" : " (incomplete)");
      if (*nodes) {
        for (const tacit::Vec2 p : r.elvd_nodes) std::printf("N %.17g %.17g\n", p.x, p.y);
        for (const tacit::Vec2 p : r.elvd_boundary_nodes) std::printf("B %.17g %.17g\n", p.x, p.y);
      }
      return 0;
    });
  });
}

/// `auth`: sign and verify cost per packet of the authenticated channel (bench/auth/).
void add_auth_command(CLI::App& app, int& exit_code) {
  using namespace tacit::bench;
  auto opts = std::make_shared<AuthBenchOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "auth", "µs per packet to sign and verify team packets, against a plain channel");
  cmd->add_option("--packets", opts->packets, "packets per path per block")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}));
  cmd->add_option("--blocks", opts->blocks, "measured blocks (paths alternate)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  cmd->add_option("--size", opts->size, "application payload bytes (max 112)")
      ->check(CLI::Range(std::size_t{0}, std::size_t{112}));
  cmd->add_option("--seed", opts->seed, "key and payload bytes");
  cmd->add_flag("--json", *json, "print JSON instead of the table");
  cmd->callback([opts, json, &exit_code] {
    run_subcommand("auth", exit_code, [&] { return print_report(run_auth_bench(*opts), *json); });
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tacit-bench: benchmarks (results are ratios against a baseline of the same run)"};
  app.require_subcommand(1);
  int exit_code = 0;
  add_transport_commands(app, exit_code);
  add_core_command(app, exit_code);
  add_voronoi_once_command(app, exit_code);
  add_auth_command(app, exit_code);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}

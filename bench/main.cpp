// tacit-bench: benchmarks of tacit, one subcommand per area (see docs/performance.md).
#include <CLI/CLI.hpp>

#include "transport/transport_bench.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tacit-bench: benchmarks (results are ratios against a baseline of the same run)"};
  app.require_subcommand(1);
  int exit_code = 0;
  tacit::bench::add_transport_commands(app, exit_code);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}

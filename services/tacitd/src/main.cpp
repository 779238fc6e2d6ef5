// tacitd: the per-robot tacit daemon (docs/tacitd.md).
//
//   tacitd --config robot.yaml [--check] [--stats-file out.json]
//
// Exit codes: 0 clean stop (or --check passed), 1 runtime failure, 2 bad command line/config.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "tacit/daemon/config.hpp"
#include "tacit/daemon/logging.hpp"
#include "tacit/daemon/run.hpp"

int main(int argc, char** argv) {
  using namespace tacit;
  // First thing, before any thread exists: the daemon reads its signals from a signalfd.
  if (!block_daemon_signals()) {
    std::cerr << "tacitd: cannot block signals\n";
    return kExitRuntimeError;
  }
  RunOptions options;
  bool check = false;
  CLI::App app{"tacit per-robot daemon: role assignment under a radio budget"};
  app.add_option("--config", options.config_path, "robot YAML config")->required();
  app.add_flag("--check", check, "validate the config and exit (0 valid, 2 invalid)");
  app.add_option("--stats-file", options.stats_file,
                 "write JSON statistics here on exit (overrides stats_file)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitConfigError;
  }
  DaemonConfig config;
  try {
    config = load_daemon_config(options.config_path);
  } catch (const ConfigError& e) {
    std::cerr << "tacitd: invalid config: " << e.what() << "\n";
    return kExitConfigError;
  }
  if (check) {
    std::cout << options.config_path << ": OK (team " << config.team << ", robot " << config.robot
              << ", " << config.transport << ", domain " << config.domain << ")\n";
    return kExitOk;
  }
  setup_daemon_logging(config.log_level, "robot " + std::to_string(config.robot));
  return run_daemon(config, options);
}

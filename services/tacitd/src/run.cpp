#include "tacit/daemon/run.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <memory>

#include "signal_fd.hpp"
#include "tacit/daemon/daemon.hpp"

namespace tacit {

bool block_daemon_signals() {
  const sigset_t set = daemon_signals();
  return sigprocmask(SIG_BLOCK, &set, nullptr) == 0;
}

int run_daemon(const DaemonConfig& config, const RunOptions& options) {
  std::unique_ptr<Daemon> daemon;
  try {
    daemon = std::make_unique<Daemon>(config, options);
  } catch (const DaemonStartError& e) {
    spdlog::error("{}", e.what());
    return kExitRuntimeError;
  }
  return daemon->run();
}

}  // namespace tacit

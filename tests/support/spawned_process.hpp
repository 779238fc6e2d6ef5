#pragma once
// Test support: one child process (a tacitd) with its stdout and stderr written to files.
// Killed (SIGKILL) and reaped on destruction, so a failing test leaves no process behind; every
// wait is bounded. Header-only; used by the multi-process daemon tests.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace tacit::test {

class SpawnedProcess {
 public:
  struct Options {
    std::string stdout_path;  ///< created or truncated
    std::string stderr_path;  ///< created or truncated; empty: stderr goes to stdout_path
    std::map<std::string, std::string> set_env;  ///< added to or replaced in our environment
    std::set<std::string> unset_env;             ///< left out of our environment
  };

  /// Starts argv[0] (a path, not searched in PATH) with argv[1..]. Throws std::runtime_error if
  /// argv is empty or the spawn fails.
  SpawnedProcess(const std::vector<std::string>& argv, const Options& options) {
    if (argv.empty()) throw std::runtime_error("SpawnedProcess: empty argv");
    std::vector<std::string> args = argv;
    std::vector<char*> argp;
    for (auto& a : args) argp.push_back(a.data());
    argp.push_back(nullptr);
    std::vector<std::string> env;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string kv = *e;
      const std::string key = kv.substr(0, kv.find('='));
      if (options.unset_env.count(key) == 0 && options.set_env.count(key) == 0) env.push_back(kv);
    }
    for (const auto& [k, v] : options.set_env) env.push_back(k + "=" + v);
    std::vector<char*> envp;
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, options.stdout_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (options.stderr_path.empty())
      posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    else
      posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, options.stderr_path.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, argp[0], &fa, nullptr, argp.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("posix_spawn of " + argv[0] + " failed: error " +
                               std::to_string(rc));
    }
  }
  ~SpawnedProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  SpawnedProcess(const SpawnedProcess&) = delete;
  SpawnedProcess& operator=(const SpawnedProcess&) = delete;

  pid_t pid() const { return pid_; }

  /// Sends `sig` while the child has not been reaped.
  void signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }

  /// The exit code if the child ends within `timeout` (reaped), -signo if a signal ended it, or
  /// nullopt if it still runs.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int status = 0;
      if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
      }
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace tacit::test

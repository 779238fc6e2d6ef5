#pragma once
// A child process with its stdin and stdout connected to us, for tests and benchmarks that need
// a real second process (a DDS peer). The destructor always ends and reaps the child: it closes
// stdin, waits a bounded time, then SIGKILLs it. Not thread-safe.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tacit {

class ChildProcess {
 public:
  /// Starts `argv[0]` (a path, not searched in PATH) with the arguments argv[1..]. The child's
  /// stderr is inherited. Throws std::runtime_error if argv is empty or the spawn fails.
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }

  /// Next line of the child's stdout (without the newline), waiting at most `timeout`.
  /// Returns nullopt on timeout or when the child closed its stdout.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);

  /// Reads lines until one starts with `prefix` and returns the rest of that line (after the
  /// prefix); other lines are dropped. nullopt if `timeout` passes or stdout closes first.
  std::optional<std::string> wait_for_line(std::string_view prefix,
                                           std::chrono::milliseconds timeout);

  /// Writes `line` + '\n' to the child's stdin. Returns false if that failed (child gone).
  bool write_line(std::string_view line);

  /// Closes the child's stdin (a peer takes EOF as "stop"). Idempotent.
  void close_stdin();

  /// Waits at most `timeout` for the child to exit and reaps it. Returns its exit status
  /// (128 + signal number if killed by a signal), or nullopt if it is still running.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);

  /// Sends SIGKILL (if still running) and reaps the child. Idempotent.
  void kill();

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int stdout_fd_ = -1;
  std::optional<int> exit_status_;
  std::string buffer_;
  bool eof_ = false;
};

}  // namespace tacit

#pragma once
// tacit::ChildProcess: one child process (fork + execve), the only way tacit starts programs
// (team-up's daemons and simulator, the multi-process tests, the benchmarks).
//
// - The child's stdin, stdout and stderr are each inherited, connected to this process or
//   redirected to a file (ChildOptions).
// - Spawning is safe in a multi-threaded process (DDS threads): everything (argv, the
//   environment, the files) is prepared before fork(), and the child only calls async-signal-safe
//   functions (sigaction, prctl, getppid, sigprocmask, dup2, execve, write, _exit) until execve.
//   The child starts with an empty signal mask; signals ignored here stay ignored in it.
// - A failed execve is reported to the constructor through a close-on-exec pipe, so a child that
//   could not start is an exception, not an exit code 127.
// - Every descriptor this class holds is close-on-exec: other children do not inherit them.
// - The destructor always ends and reaps the child (ChildOptions::grace, then SIGKILL), so an
//   exception or a failed test leaves no process behind.
//
// An object is one run of one program. To run a program again (team-up restarts a daemon),
// construct a new object. Not thread-safe: one thread uses an object at a time.
#include <sys/types.h>

#include <chrono>
#include <iosfwd>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace tacit {

/// How a child process ended: it exited with a code, or a signal killed it.
class ExitStatus {
 public:
  enum class Kind { exited, signaled };

  /// The child called exit(code) (or returned code from main). `code` is 0..255.
  static ExitStatus exited(int code) { return ExitStatus(Kind::exited, code); }
  /// Signal `signo` ended the child.
  static ExitStatus signaled(int signo) { return ExitStatus(Kind::signaled, signo); }
  /// From a status word of waitpid(). Precondition: WIFEXITED or WIFSIGNALED holds for it
  /// (waitpid without WUNTRACED / WCONTINUED reports nothing else). Throws std::invalid_argument
  /// otherwise.
  static ExitStatus from_wait_status(int status);

  Kind kind() const { return kind_; }
  bool is_exit() const { return kind_ == Kind::exited; }
  bool is_signal() const { return kind_ == Kind::signaled; }
  /// The exit code (is_exit()) or the signal number (is_signal()).
  int value() const { return value_; }
  /// True for "exit 0".
  bool success() const { return kind_ == Kind::exited && value_ == 0; }
  /// "exit N" or "signal N" (team-up's JSON uses these strings).
  std::string describe() const;

  friend bool operator==(const ExitStatus&, const ExitStatus&) = default;

 private:
  ExitStatus(Kind kind, int value) : kind_(kind), value_(value) {}
  Kind kind_;
  int value_;
};

/// Writes describe() (for test failure messages).
std::ostream& operator<<(std::ostream& os, const ExitStatus& status);

/// How to start a ChildProcess. Default: stdin, stdout and stderr inherited, our environment,
/// the child killed at once when the object is destroyed.
struct ChildOptions {
  enum class Input {
    inherit,  ///< the child reads our stdin
    pipe,     ///< ChildProcess::write / write_line / close_stdin (a socket: no SIGPIPE here)
    file,     ///< the file `stdin_path`, opened read-only
  };
  enum class Output {
    inherit,  ///< the child writes to our stdout
    pipe,     ///< ChildProcess::read_line / wait_for_line / read_to_eof
    file,     ///< the file `stdout_path` (see `append`)
  };
  enum class ErrorOutput {
    inherit,         ///< the child writes to our stderr
    same_as_stdout,  ///< wherever the child's stdout goes (2>&1)
    file,            ///< the file `stderr_path` (see `append`)
  };

  Input stdin_from = Input::inherit;
  std::string stdin_path;  ///< for Input::file
  Output stdout_to = Output::inherit;
  std::string stdout_path;  ///< for Output::file
  ErrorOutput stderr_to = ErrorOutput::inherit;
  std::string stderr_path;  ///< for ErrorOutput::file (not stdout_path: use same_as_stdout)
  /// Output files are created (mode 0644) if missing; true appends to them, false truncates.
  bool append = false;

  /// The child's environment is ours, without the names in `unset_env`, with `set_env` added
  /// (replacing a variable of the same name).
  std::map<std::string, std::string> set_env;
  std::set<std::string> unset_env;

  /// The kernel SIGKILLs the child when the thread that constructed the ChildProcess ends
  /// (PR_SET_PDEATHSIG; for the main thread: when this process ends, even by SIGKILL). If this
  /// process is already gone when the child starts, the child exits 127 before execve.
  bool die_with_parent = false;

  /// What the destructor does with a child still running: close its stdin (if a pipe), wait up
  /// to `grace` for it to exit, then SIGKILL it. 0: SIGKILL at once.
  std::chrono::milliseconds grace{0};
};

class ChildProcess {
 public:
  /// Starts the program `argv[0]` (a path: not searched in PATH) with the arguments argv[1..]
  /// (argv[0] is also the child's argv[0]) as ChildOptions say, and returns once the child has
  /// called execve successfully.
  /// Throws std::invalid_argument if argv is empty or an option lacks its path (Input::file
  /// with an empty stdin_path, ...); std::runtime_error (text: the step, the path and strerror)
  /// if a file cannot be opened, a pipe, socket pair or fork fails, or execve fails (no such
  /// file, not executable, ...: the child then exits 127 and is reaped before the throw). In
  /// every case no child is left behind.
  explicit ChildProcess(std::vector<std::string> argv, ChildOptions options = {});
  /// Ends and reaps the child if it still runs (ChildOptions::grace, then SIGKILL); closes the
  /// pipes. Never throws.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The child's process id (kept after it was reaped, for messages only: the id may be reused).
  pid_t pid() const { return pid_; }

  // --- the process ---

  /// Whether the child still runs. Does not block: a child that has exited is reaped here.
  /// Throws std::runtime_error if waitpid fails (the child was reaped elsewhere: SIGCHLD set to
  /// SIG_IGN, or waitpid(-1)).
  bool running();

  /// Waits at most `timeout` (0: does not block) for the child to end and reaps it. Returns its
  /// exit status, also on later calls, or nullopt if it still runs after `timeout`.
  /// Throws std::runtime_error as running() does.
  std::optional<ExitStatus> wait(std::chrono::milliseconds timeout);
  /// Waits (without a bound) for the child to end, reaps it and returns its exit status.
  /// Throws std::runtime_error as running() does.
  ExitStatus wait();

  /// The exit status if the child has been reaped (by running, wait or kill), else nullopt.
  /// Does not look at the process.
  std::optional<ExitStatus> status() const { return status_; }

  /// Sends signal `sig` to the child if it has not been reaped (never to a reused pid). Returns
  /// whether it was sent. Throws std::runtime_error if kill() fails for a reason other than the
  /// child having exited in the meantime (e.g. EINVAL: not a signal number).
  bool signal(int sig);

  /// SIGKILLs the child (if it has not been reaped) and reaps it; returns its exit status
  /// ("signal 9", or how it ended before the signal arrived). Idempotent.
  /// Throws std::runtime_error as running() does.
  ExitStatus kill();

  // --- stdin (ChildOptions::Input::pipe) ---

  /// Writes `data` to the child's stdin, blocking while the socket buffer is full. Returns false
  /// if that failed: the child has closed its stdin or exited (no SIGPIPE is raised), or
  /// close_stdin() was called. Throws std::logic_error if stdin is not Input::pipe.
  bool write(std::string_view data);
  /// write(line + "\n").
  bool write_line(std::string_view line);
  /// Closes the child's stdin (the child reads EOF). Idempotent; does nothing unless
  /// Input::pipe.
  void close_stdin();

  // --- stdout (ChildOptions::Output::pipe) ---

  /// The next line of the child's stdout, without its '\n', waiting at most `timeout`. Returns
  /// nullopt on timeout, or at EOF (child closed its stdout; a last line without '\n' is
  /// returned first). Throws std::logic_error if stdout is not Output::pipe, std::runtime_error
  /// if reading fails.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);

  /// Reads lines until one starts with `prefix` and returns the rest of it; earlier lines are
  /// dropped. nullopt if `timeout` passes or EOF comes first. Throws as read_line does.
  std::optional<std::string> wait_for_line(std::string_view prefix,
                                           std::chrono::milliseconds timeout);

  /// Everything the child writes to stdout until it closes it (what read_line has not returned
  /// yet included), waiting at most `timeout` for EOF. nullopt on timeout (what was read stays
  /// for the next call). Throws as read_line does.
  std::optional<std::string> read_to_eof(std::chrono::milliseconds timeout);

 private:
  /// Reads once from stdout into buffer_ within `timeout`; false on timeout.
  bool fill(std::chrono::milliseconds timeout);
  /// Reaps the child if it has ended (blocking: waits for it); returns whether it was reaped.
  bool reap(bool block);

  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
  int stdin_fd_ = -1;
  int stdout_fd_ = -1;
  bool stdin_piped_ = false;
  bool stdout_piped_ = false;
  bool eof_ = false;
  std::string buffer_;
  std::chrono::milliseconds grace_{0};
};

}  // namespace tacit

#include "tacit/process/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <thread>
#include <utility>

extern char** environ;

namespace tacit {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::runtime_error sys_error(const std::string& what, int err) {
  return std::runtime_error("ChildProcess: " + what + ": " + std::strerror(err));
}

/// A descriptor closed on scope exit unless released.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& other) noexcept : fd_(other.release()) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) reset(other.release());
    return *this;
  }
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

/// `fd` moved to a number >= 3 (close-on-exec), so that the child's dup2 onto 0, 1 and 2 cannot
/// overwrite it.
Fd above_stdio(int fd, const std::string& what) {
  Fd owned(fd);
  if (fd > STDERR_FILENO) return owned;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, STDERR_FILENO + 1);
  if (moved < 0) throw sys_error(what + ": fcntl", errno);
  owned.reset(moved);
  return owned;
}

Fd open_file(const std::string& path, int flags, const char* role) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0) throw sys_error(std::string("cannot open ") + role + " file '" + path + "'", errno);
  return above_stdio(fd, role);
}

milliseconds left_until(Clock::time_point deadline) {
  return std::max(milliseconds(0),
                  std::chrono::duration_cast<milliseconds>(deadline - Clock::now()));
}

/// What the child does between fork and execve (only async-signal-safe calls): `fds` are the
/// descriptors for 0, 1, 2 (-1: leave as is; -2 for 2: a copy of 1).
struct ChildPlan {
  int fds[3] = {-1, -1, -1};
  bool die_with_parent = false;
  pid_t parent = 0;
  int report_fd = -1;
  const char* path = nullptr;
  char* const* argv = nullptr;
  char* const* envp = nullptr;
};

[[noreturn]] void child_fail(int report_fd) {
  const int err = errno;
  ssize_t ignored = ::write(report_fd, &err, sizeof err);
  (void)ignored;
  _exit(127);
}

[[noreturn]] void run_child(const ChildPlan& p) {
  // The parent blocked every signal around fork(): none of its handlers can run here. Caught
  // signals get their default action back before the mask is cleared (execve would reset them
  // too; ignored ones stay ignored, as execve keeps them).
  for (int sig = 1; sig < NSIG; ++sig) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0) continue;
    const bool caught = (old.sa_flags & SA_SIGINFO) != 0 ||
                        (old.sa_handler != SIG_DFL && old.sa_handler != SIG_IGN);
    if (!caught) continue;
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    ::sigaction(sig, &dfl, nullptr);
  }
  if (p.die_with_parent) {
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0) child_fail(p.report_fd);
    if (::getppid() != p.parent) _exit(127);  // the parent is already gone
  }
  sigset_t none;
  sigemptyset(&none);
  if (::sigprocmask(SIG_SETMASK, &none, nullptr) != 0) child_fail(p.report_fd);
  for (int target = 0; target < 3; ++target) {
    int fd = p.fds[target];
    if (target == STDERR_FILENO && fd == -2) fd = STDOUT_FILENO;
    if (fd < 0) continue;
    // dup2 clears close-on-exec on the copy; the sources are all > 2 or stdout itself.
    if (::dup2(fd, target) < 0) child_fail(p.report_fd);
  }
  ::execve(p.path, p.argv, p.envp);
  child_fail(p.report_fd);
}

}  // namespace

// --- ExitStatus ---

ExitStatus ExitStatus::from_wait_status(int status) {
  if (WIFEXITED(status)) return exited(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return signaled(WTERMSIG(status));
  throw std::invalid_argument("ExitStatus: wait status " + std::to_string(status) +
                              " is neither an exit nor a signal");
}

std::string ExitStatus::describe() const {
  return (kind_ == Kind::exited ? "exit " : "signal ") + std::to_string(value_);
}

std::ostream& operator<<(std::ostream& os, const ExitStatus& status) {
  return os << status.describe();
}

// --- ChildProcess ---

ChildProcess::ChildProcess(std::vector<std::string> argv, ChildOptions options)
    : grace_(options.grace) {
  using Input = ChildOptions::Input;
  using Output = ChildOptions::Output;
  using ErrorOutput = ChildOptions::ErrorOutput;
  if (argv.empty()) throw std::invalid_argument("ChildProcess: empty argv");
  if (options.stdin_from == Input::file && options.stdin_path.empty())
    throw std::invalid_argument("ChildProcess: stdin from a file without stdin_path");
  if (options.stdout_to == Output::file && options.stdout_path.empty())
    throw std::invalid_argument("ChildProcess: stdout to a file without stdout_path");
  if (options.stderr_to == ErrorOutput::file && options.stderr_path.empty())
    throw std::invalid_argument("ChildProcess: stderr to a file without stderr_path");

  // argv and the environment, as execve wants them.
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string_view kv(*e);
    const std::string key(kv.substr(0, kv.find('=')));
    if (options.unset_env.count(key) == 0 && options.set_env.count(key) == 0) env.emplace_back(kv);
  }
  for (const auto& [k, v] : options.set_env) env.push_back(k + "=" + v);
  std::vector<char*> envp;
  envp.reserve(env.size() + 1);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  // The child's ends (closed here after fork) and ours.
  Fd child_in, child_out, child_err, our_in, our_out;
  const int out_flags = O_WRONLY | O_CREAT | (options.append ? O_APPEND : O_TRUNC);
  if (options.stdin_from == Input::pipe) {
    // A socket, not a pipe: send(MSG_NOSIGNAL) to a child that is gone fails with EPIPE instead
    // of raising SIGPIPE here.
    int pair[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0)
      throw sys_error("socketpair for stdin", errno);
    our_in = above_stdio(pair[0], "stdin");
    child_in = above_stdio(pair[1], "stdin");
  } else if (options.stdin_from == Input::file) {
    child_in = open_file(options.stdin_path, O_RDONLY, "stdin");
  }
  if (options.stdout_to == Output::pipe) {
    int p[2];
    if (::pipe2(p, O_CLOEXEC) != 0) throw sys_error("pipe for stdout", errno);
    our_out = above_stdio(p[0], "stdout");
    child_out = above_stdio(p[1], "stdout");
  } else if (options.stdout_to == Output::file) {
    child_out = open_file(options.stdout_path, out_flags, "stdout");
  }
  if (options.stderr_to == ErrorOutput::file)
    child_err = open_file(options.stderr_path, out_flags, "stderr");

  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw sys_error("pipe for the exec report", errno);
  Fd report_read = above_stdio(report[0], "exec report");
  Fd report_write = above_stdio(report[1], "exec report");

  ChildPlan plan;
  plan.fds[0] = child_in.get();
  plan.fds[1] = child_out.get();
  plan.fds[2] = options.stderr_to == ErrorOutput::same_as_stdout ? -2 : child_err.get();
  plan.die_with_parent = options.die_with_parent;
  plan.parent = ::getpid();
  plan.report_fd = report_write.get();
  plan.path = args[0];
  plan.argv = args.data();
  plan.envp = envp.data();

  sigset_t all, before;
  sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &before);
  const pid_t pid = ::fork();
  if (pid == 0) run_child(plan);
  const int fork_errno = errno;
  ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
  if (pid < 0) throw sys_error("fork", fork_errno);

  // Parent: EOF on the report pipe means execve succeeded (the pipe was close-on-exec).
  report_write.reset();
  child_in.reset();
  child_out.reset();
  child_err.reset();
  int child_errno = 0;
  ssize_t n;
  do {
    n = ::read(report_read.get(), &child_errno, sizeof child_errno);
  } while (n < 0 && errno == EINTR);
  if (n != 0) {
    int st = 0;
    while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    if (n < 0) throw sys_error("reading the exec report of " + argv[0], errno);
    throw sys_error("cannot execute '" + argv[0] + "'", child_errno);
  }
  pid_ = pid;
  stdin_piped_ = options.stdin_from == Input::pipe;
  stdout_piped_ = options.stdout_to == Output::pipe;
  stdin_fd_ = our_in.release();
  stdout_fd_ = our_out.release();
}

ChildProcess::~ChildProcess() {
  try {
    close_stdin();
    if (!status_ && grace_.count() > 0) wait(grace_);
    if (!status_) kill();
  } catch (const std::exception&) {
    // Reaped elsewhere: nothing left to end.
  }
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
}

bool ChildProcess::reap(bool block) {
  if (status_) return true;
  for (;;) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, block ? 0 : WNOHANG);
    if (r == pid_) {
      status_ = ExitStatus::from_wait_status(st);
      return true;
    }
    if (r == 0) return false;
    if (errno == EINTR) continue;
    throw sys_error("waitpid " + std::to_string(pid_), errno);
  }
}

bool ChildProcess::running() {
  return !reap(false);
}

std::optional<ExitStatus> ChildProcess::wait(milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  auto pause = milliseconds(1);
  while (!reap(false)) {
    const milliseconds left = left_until(deadline);
    if (left.count() == 0) return std::nullopt;
    std::this_thread::sleep_for(std::min(pause, left));
    pause = std::min(pause * 2, milliseconds(10));
  }
  return status_;
}

ExitStatus ChildProcess::wait() {
  reap(true);
  return *status_;
}

bool ChildProcess::signal(int sig) {
  if (status_) return false;
  if (::kill(pid_, sig) == 0) return true;
  if (errno == ESRCH) return false;
  throw sys_error("kill(" + std::to_string(pid_) + ", " + std::to_string(sig) + ")", errno);
}

ExitStatus ChildProcess::kill() {
  if (!status_) {
    ::kill(pid_, SIGKILL);  // a zombie (ESRCH) is reaped below all the same
    reap(true);
  }
  return *status_;
}

bool ChildProcess::write(std::string_view data) {
  if (!stdin_piped_) throw std::logic_error("ChildProcess::write: stdin is not a pipe");
  if (stdin_fd_ < 0) return false;
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(stdin_fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool ChildProcess::write_line(std::string_view line) {
  std::string data(line);
  data += '\n';
  return write(data);
}

void ChildProcess::close_stdin() {
  if (stdin_fd_ >= 0) ::close(std::exchange(stdin_fd_, -1));
}

bool ChildProcess::fill(milliseconds timeout) {
  pollfd p{stdout_fd_, POLLIN, 0};
  int n;
  do {
    n = ::poll(&p, 1, static_cast<int>(std::min<milliseconds::rep>(timeout.count(), 1 << 30)));
  } while (n < 0 && errno == EINTR);
  if (n < 0) throw sys_error("poll on stdout", errno);
  if (n == 0) return false;
  char chunk[4096];
  ssize_t got;
  do {
    got = ::read(stdout_fd_, chunk, sizeof chunk);
  } while (got < 0 && errno == EINTR);
  if (got < 0) throw sys_error("reading stdout", errno);
  if (got == 0)
    eof_ = true;
  else
    buffer_.append(chunk, static_cast<std::size_t>(got));
  return true;
}

std::optional<std::string> ChildProcess::read_line(milliseconds timeout) {
  if (!stdout_piped_) throw std::logic_error("ChildProcess::read_line: stdout is not a pipe");
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (eof_) {
      if (buffer_.empty()) return std::nullopt;
      return std::exchange(buffer_, std::string());
    }
    if (!fill(left_until(deadline))) return std::nullopt;
  }
}

std::optional<std::string> ChildProcess::wait_for_line(std::string_view prefix,
                                                       milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    auto line = read_line(left_until(deadline));
    if (!line) return std::nullopt;
    if (line->compare(0, prefix.size(), prefix) == 0) return line->substr(prefix.size());
  }
}

std::optional<std::string> ChildProcess::read_to_eof(milliseconds timeout) {
  if (!stdout_piped_) throw std::logic_error("ChildProcess::read_to_eof: stdout is not a pipe");
  const auto deadline = Clock::now() + timeout;
  while (!eof_)
    if (!fill(left_until(deadline))) return std::nullopt;
  return std::exchange(buffer_, std::string());
}

}  // namespace tacit

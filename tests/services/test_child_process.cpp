// tacit::ChildProcess (services/process): pipes both ways, exit statuses, files, environment,
// die_with_parent, the destructor's grace, spawn errors and spawning from many threads. The
// children are /bin/sh scripts; every wait is bounded.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/temp_dir.hpp"
#include "tacit/process/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using tacit::ChildOptions;
using tacit::ChildProcess;
using tacit::ExitStatus;

std::vector<std::string> sh(const std::string& script) {
  return {"/bin/sh", "-c", script};
}

ChildOptions piped() {
  ChildOptions o;
  o.stdin_from = ChildOptions::Input::pipe;
  o.stdout_to = ChildOptions::Output::pipe;
  return o;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Waits up to `timeout` for a (re-parented) process `pid` to end; its wait status or -1.
int reap_within(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return st;
    std::this_thread::sleep_for(10ms);
  }
  return -1;
}

}  // namespace

TEST_CASE("ExitStatus describes an exit code and a signal as team-up reports them") {
  CHECK(ExitStatus::exited(0).describe() == "exit 0");
  CHECK(ExitStatus::exited(3).describe() == "exit 3");
  CHECK(ExitStatus::signaled(9).describe() == "signal 9");
  CHECK(ExitStatus::exited(0).success());
  CHECK_FALSE(ExitStatus::exited(1).success());
  CHECK_FALSE(ExitStatus::signaled(15).success());
  CHECK(ExitStatus::exited(9) != ExitStatus::signaled(9));
  CHECK(ExitStatus::from_wait_status(3 << 8) == ExitStatus::exited(3));
  CHECK(ExitStatus::from_wait_status(SIGKILL) == ExitStatus::signaled(SIGKILL));
  CHECK_THROWS_AS(ExitStatus::from_wait_status(0x137f), std::invalid_argument);  // stopped
}

TEST_CASE("ChildProcess: lines both ways and the exit code and no SIGPIPE after the child left") {
  ChildProcess p(sh("echo hello; read x; echo got $x; printf tail; exit 3"), piped());
  CHECK(p.pid() > 0);
  CHECK(p.read_line(5000ms) == std::optional<std::string>("hello"));
  REQUIRE(p.write_line("abc"));
  CHECK(p.wait_for_line("got ", 5000ms) == std::optional<std::string>("abc"));
  CHECK(p.read_line(5000ms) == std::optional<std::string>("tail"));  // the last line, no '\n'
  CHECK(p.wait(5000ms) == ExitStatus::exited(3));
  CHECK(p.status() == ExitStatus::exited(3));
  CHECK(p.wait(0ms) == ExitStatus::exited(3));  // again: the same status
  CHECK_FALSE(p.running());
  CHECK_FALSE(p.read_line(100ms));    // EOF
  CHECK_FALSE(p.write_line("late"));  // child gone: false, and this process gets no SIGPIPE
  CHECK_FALSE(p.signal(SIGTERM));     // reaped: never signals a reused pid
}

TEST_CASE("ChildProcess: read_to_eof returns all output and close_stdin gives the child EOF") {
  ChildProcess p(sh("cat; echo end"), piped());
  REQUIRE(p.write("one\ntwo"));
  CHECK_FALSE(p.read_to_eof(200ms));  // cat still waits for stdin
  p.close_stdin();
  p.close_stdin();  // idempotent
  CHECK(p.read_to_eof(5000ms) == std::optional<std::string>("one\ntwoend\n"));
  CHECK(p.wait() == ExitStatus::exited(0));
}

TEST_CASE("ChildProcess: kill and signal end the child with their signal") {
  {
    ChildProcess p(sh("exec sleep 30"), piped());
    CHECK_FALSE(p.read_line(50ms));
    CHECK_FALSE(p.wait(10ms));
    CHECK(p.running());
    CHECK_FALSE(p.status());
    CHECK(p.kill() == ExitStatus::signaled(SIGKILL));
    CHECK(p.kill().describe() == "signal 9");  // idempotent
    CHECK(p.wait(0ms) == ExitStatus::signaled(9));
  }
  {
    ChildProcess p(sh("exec sleep 30"));
    CHECK(p.signal(SIGTERM));
    CHECK(p.wait(5000ms) == ExitStatus::signaled(SIGTERM));
    CHECK(p.status()->describe() == "signal 15");
  }
}

TEST_CASE("ChildProcess: the destructor kills at once without grace and waits with it") {
  tacit::test::TempDir dir("child");
  {
    // grace 0: SIGKILL at once, also for a child that ignores EOF and SIGTERM.
    const auto t0 = std::chrono::steady_clock::now();
    { ChildProcess p(sh("trap '' TERM; exec sleep 30"), piped()); }
    CHECK(std::chrono::steady_clock::now() - t0 < 2s);
  }
  {
    // grace: stdin closed, then the child has time to finish its work.
    const fs::path done = dir.path / "done";
    ChildOptions o = piped();
    o.grace = 5000ms;
    { ChildProcess p(sh("cat >/dev/null; sleep 0.2; echo bye > '" + done.string() + "'"), o); }
    CHECK(slurp(done) == "bye\n");
  }
  {
    // grace passes: then SIGKILL.
    ChildOptions o = piped();
    o.grace = 200ms;
    const auto t0 = std::chrono::steady_clock::now();
    { ChildProcess p(sh("trap '' TERM; exec sleep 30"), o); }
    CHECK(std::chrono::steady_clock::now() - t0 < 2s);
  }
}

TEST_CASE("ChildProcess: output files are truncated or appended to and stderr follows stdout") {
  tacit::test::TempDir dir("child");
  const fs::path out = dir.path / "out.log";
  const fs::path err = dir.path / "err.log";
  std::ofstream(out) << "old\n";
  ChildOptions o;
  o.stdout_to = ChildOptions::Output::file;
  o.stdout_path = out.string();
  o.stderr_to = ChildOptions::ErrorOutput::same_as_stdout;
  o.append = true;
  CHECK(ChildProcess(sh("echo out; echo err >&2"), o).wait() == ExitStatus::exited(0));
  CHECK(slurp(out) == "old\nout\nerr\n");
  o.append = false;
  o.stderr_to = ChildOptions::ErrorOutput::file;
  o.stderr_path = err.string();
  CHECK(ChildProcess(sh("echo new; echo oops >&2"), o).wait() == ExitStatus::exited(0));
  CHECK(slurp(out) == "new\n");
  CHECK(slurp(err) == "oops\n");
}

TEST_CASE("ChildProcess: stdin from a file") {
  tacit::test::TempDir dir("child");
  const fs::path in = dir.path / "in.txt";
  std::ofstream(in) << "line 1\nline 2\n";
  ChildOptions o;
  o.stdin_from = ChildOptions::Input::file;
  o.stdin_path = in.string();
  o.stdout_to = ChildOptions::Output::pipe;
  ChildProcess p(sh("wc -l"), o);
  const auto text = p.read_to_eof(5000ms);
  REQUIRE(text);
  CHECK(text->find('2') != std::string::npos);
  CHECK(p.wait() == ExitStatus::exited(0));
}

TEST_CASE("ChildProcess: the environment is ours with variables set and unset") {
  ::setenv("TACIT_CHILD_KEPT", "kept", 1);
  ::setenv("TACIT_CHILD_GONE", "gone", 1);
  ::setenv("TACIT_CHILD_REPLACED", "old", 1);
  ChildOptions o;
  o.stdout_to = ChildOptions::Output::pipe;
  o.set_env = {{"TACIT_CHILD_NEW", "new"}, {"TACIT_CHILD_REPLACED", "replaced"}};
  o.unset_env = {"TACIT_CHILD_GONE"};
  ChildProcess p(sh("echo \"$TACIT_CHILD_KEPT ${TACIT_CHILD_GONE-unset} $TACIT_CHILD_NEW "
                    "$TACIT_CHILD_REPLACED\"; env | grep -c '^TACIT_CHILD_REPLACED='"),
                 o);
  CHECK(p.read_line(5000ms) == std::optional<std::string>("kept unset new replaced"));
  CHECK(p.read_line(5000ms) == std::optional<std::string>("1"));  // one definition only
  CHECK(p.wait(5000ms) == ExitStatus::exited(0));
}

TEST_CASE("ChildProcess: the child starts with an empty signal mask and default handlers") {
  sigset_t block, before;
  sigemptyset(&block);
  sigaddset(&block, SIGTERM);
  ::pthread_sigmask(SIG_BLOCK, &block, &before);
  {
    ChildProcess p(sh("exec sleep 30"));
    CHECK(p.signal(SIGTERM));
    CHECK(p.wait(5000ms) == ExitStatus::signaled(SIGTERM));
  }
  ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
}

TEST_CASE("ChildProcess: die_with_parent kills the grandchild when its parent exits") {
  // This process adopts orphans (a subreaper), so the grandchild's end is seen here.
  REQUIRE(::prctl(PR_SET_CHILD_SUBREAPER, 1) == 0);
  for (const bool die : {true, false}) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t middle = ::fork();
    REQUIRE(middle >= 0);
    if (middle == 0) {
      ::close(fds[0]);
      ChildOptions o;
      o.die_with_parent = die;
      auto* child = new ChildProcess(sh("exec sleep 30"), o);  // never destroyed: _exit below
      const pid_t pid = child->pid();
      ssize_t ignored = ::write(fds[1], &pid, sizeof pid);
      (void)ignored;
      _exit(0);
    }
    ::close(fds[1]);
    pid_t grandchild = -1;
    REQUIRE(::read(fds[0], &grandchild, sizeof grandchild) == sizeof grandchild);
    ::close(fds[0]);
    int st = 0;
    REQUIRE(::waitpid(middle, &st, 0) == middle);
    INFO("die_with_parent " << die);
    if (die) {
      const int gst = reap_within(grandchild, 5000ms);
      REQUIRE(gst != -1);
      CHECK(ExitStatus::from_wait_status(gst) == ExitStatus::signaled(SIGKILL));
    } else {
      CHECK(reap_within(grandchild, 300ms) == -1);  // still running
      ::kill(grandchild, SIGKILL);
      CHECK(reap_within(grandchild, 5000ms) != -1);
    }
  }
}

TEST_CASE("ChildProcess: spawn errors throw and leave no child") {
  CHECK_THROWS_AS(ChildProcess({"/nonexistent/binary"}), std::runtime_error);
  CHECK_THROWS_WITH(
      ChildProcess({"/nonexistent/binary"}),
      Catch::Contains("/nonexistent/binary") && Catch::Contains("No such file or directory"));
  tacit::test::TempDir dir("child");
  const std::string text_file = dir.write("not-a-program", "hello\n");  // mode 0644
  CHECK_THROWS_WITH(ChildProcess({text_file}), Catch::Contains("Permission denied"));
  CHECK_THROWS_AS(ChildProcess(std::vector<std::string>{}), std::invalid_argument);
  ChildOptions o;
  o.stdout_to = ChildOptions::Output::file;
  CHECK_THROWS_AS(ChildProcess(sh("true"), o), std::invalid_argument);  // no path
  o.stdout_path = "/nonexistent/dir/out.log";
  CHECK_THROWS_WITH(ChildProcess(sh("true"), o), Catch::Contains("/nonexistent/dir/out.log"));
  ChildProcess p(sh("true"));
  CHECK_THROWS_AS(p.read_line(0ms), std::logic_error);  // stdout is not a pipe
  CHECK_THROWS_AS(p.write("x"), std::logic_error);      // stdin is not a pipe
  CHECK(p.wait(5000ms) == ExitStatus::exited(0));
  int st = 0;
  CHECK(::waitpid(-1, &st, WNOHANG) == -1);  // no other child left (errno ECHILD)
}

TEST_CASE("ChildProcess: a new object runs the program again") {
  for (int run = 0; run < 3; ++run) {
    ChildProcess p(sh("exit " + std::to_string(run)));
    CHECK(p.wait(5000ms) == ExitStatus::exited(run));
  }
}

TEST_CASE("ChildProcess: threads spawn children at the same time") {
  std::atomic<int> good{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([t, &good] {
      for (int i = 0; i < 10; ++i) {
        ChildOptions o;
        o.stdout_to = ChildOptions::Output::pipe;
        ChildProcess p(sh("echo " + std::to_string(t * 100 + i) + "; exit " + std::to_string(t)),
                       o);
        if (p.read_line(5000ms) == std::optional<std::string>(std::to_string(t * 100 + i)) &&
            p.wait(5000ms) == ExitStatus::exited(t))
          ++good;
      }
    });
  for (auto& th : threads) th.join();
  CHECK(good == 40);
}

#pragma once
// Runs the built `tacit` binary (path from the TACIT_BIN compile definition) as a child process
// with the given stdin text, and captures its exit code, stdout and stderr.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/temp_dir.hpp"
#include "tacit/process/child_process.hpp"

namespace tacit::test {

struct RunResult {
  int exit_code = -1;  ///< -1: killed by a signal
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline RunResult run_tacit(const std::vector<std::string>& args, const std::string& input) {
  TempDir dir("cli");
  const auto in = dir.path / "in.json";
  const auto out = dir.path / "out.txt";
  const auto err = dir.path / "err.txt";
  std::ofstream(in, std::ios::binary) << input;
  std::vector<std::string> argv = {TACIT_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildOptions o;
  o.stdin_from = ChildOptions::Input::file;
  o.stdin_path = in.string();
  o.stdout_to = ChildOptions::Output::file;
  o.stdout_path = out.string();
  o.stderr_to = ChildOptions::ErrorOutput::file;
  o.stderr_path = err.string();
  const ExitStatus status = ChildProcess(argv, o).wait();
  RunResult r;
  r.exit_code = status.is_exit() ? status.value() : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// `tacit solve <command>` with `input` on stdin.
inline RunResult solve(const std::string& command, const std::string& input) {
  return run_tacit({"solve", command}, input);
}

}  // namespace tacit::test

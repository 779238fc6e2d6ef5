// Install rules: `cmake --install` into a temporary prefix, then a tiny consumer project does
// find_package(tacit REQUIRED), links tacit::core, builds and runs. And the runtime component:
// programs, the systemd unit (paths rewritten to the prefix), example configs, shaper profiles
// and vendor XML land where docs/tacitd.md says.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using tacit::test::TempDir;

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `command` with output to `log`; returns the exit status.
int run(const std::string& command, const fs::path& log) {
  const std::string full = command + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(full.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

const char* kConsumerCMake = R"(cmake_minimum_required(VERSION 3.22)
project(tacit_consumer LANGUAGES CXX)
find_package(tacit 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tacit::core)
)";

const char* kConsumerMain = R"(#include <cstdio>
#include "tacit/core/codec.hpp"
#include "tacit/core/team_agent.hpp"
int main() {
  tacit::AgentConfig config;
  config.robot = 2;
  config.team_size = 3;
  tacit::TeamAgent agent(config, 7);
  tacit::PerceptionFrame frame;
  const tacit::AgentOutput out = agent.tick(0.0, frame, tacit::GameState::playing, 0);
  tacit::TeamEvent e;
  e.sender = 2;
  const auto bytes = tacit::encode_event(e);
  const bool ok = tacit::decode_event(bytes).ok();
  std::printf("consumer: %zu bytes, decoded %s, mode %s, role %d\n", bytes.size(),
              ok ? "yes" : "no", std::string(tacit::to_string(config.mode)).c_str(), out.role);
  return ok ? 0 : 1;
}
)";

}  // namespace

TEST_CASE("installed package: find_package(tacit) and tacit::core build a consumer") {
  TempDir dir("install-dev");
  const fs::path prefix = dir.path / "prefix";
  REQUIRE(run(std::string(TACIT_CMAKE_COMMAND) + " --install " + q(TACIT_BUILD_DIR) + " --prefix " +
                  q(prefix) + " --component tacit_dev",
              dir.path / "install.log") == 0);
  CHECK(fs::exists(prefix / "lib/cmake/tacit/tacitConfig.cmake"));
  CHECK(fs::exists(prefix / "lib/cmake/tacit/tacitConfigVersion.cmake"));
  CHECK(fs::exists(prefix / "include/tacit/core/team_agent.hpp"));
  CHECK(fs::exists(prefix / "include/tacit/core/vec2.hpp"));
  CHECK(fs::exists(prefix / "lib/libtacit_core_agent.a"));

  const fs::path src = dir.path / "consumer";
  fs::create_directories(src);
  std::ofstream(src / "CMakeLists.txt") << kConsumerCMake;
  std::ofstream(src / "main.cpp") << kConsumerMain;
  const fs::path build = dir.path / "consumer-build";
  const int configured =
      run(std::string(TACIT_CMAKE_COMMAND) + " -S " + q(src) + " -B " + q(build) +
              " -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=" + q(prefix) +
              // The compile and link flags this tree was built with: under a sanitizer preset
              // the installed static libraries need the sanitizer's runtime in the consumer.
              " -DCMAKE_CXX_FLAGS=" + q(TACIT_CONSUMER_CXX_FLAGS) +
              " -DCMAKE_EXE_LINKER_FLAGS=" + q(TACIT_CONSUMER_LINKER_FLAGS),
          dir.path / "configure.log");
  INFO(slurp(dir.path / "configure.log"));
  REQUIRE(configured == 0);
  const int built =
      run(std::string(TACIT_CMAKE_COMMAND) + " --build " + q(build), dir.path / "build.log");
  INFO(slurp(dir.path / "build.log"));
  REQUIRE(built == 0);
  REQUIRE(run(q(build / "consumer"), dir.path / "run.log") == 0);
  CHECK(slurp(dir.path / "run.log")
            .rfind("consumer: 22 bytes, decoded yes, mode event-elvd, role ", 0) == 0);
}

TEST_CASE("installed runtime has programs and the unit with rewritten paths and configs and data") {
  TempDir dir("install-rt");
  const fs::path prefix = dir.path / "prefix";
  REQUIRE(run(std::string(TACIT_CMAKE_COMMAND) + " --install " + q(TACIT_BUILD_DIR) + " --prefix " +
                  q(prefix) + " --component tacit_runtime",
              dir.path / "install.log") == 0);
  CHECK(fs::exists(prefix / "bin/tacitd"));
  CHECK(fs::exists(prefix / "share/tacit/shaper/spl.yaml"));
  CHECK(fs::exists(prefix / "share/tacit/dds/cyclonedds.xml"));
  CHECK(fs::exists(prefix / "share/tacit/dds/fastdds.xml"));
  CHECK(fs::exists(prefix / "share/doc/tacit/tacitd.md"));
  const std::string unit = slurp(prefix / "lib/systemd/system/tacitd@.service");
  CHECK(unit.find("Type=notify") != std::string::npos);
  CHECK(unit.find("WatchdogSec=") != std::string::npos);
  CHECK(unit.find("Restart=on-failure") != std::string::npos);
  CHECK(unit.find("ExecStart=" + (prefix / "bin/tacitd").string() +
                  " --config /etc/tacit/robot-%i.yaml") != std::string::npos);
  CHECK(unit.find("/usr/local") == std::string::npos);
  // The installed example configs point at the installed profiles and pass --check.
  const fs::path example = prefix / "share/tacit/config/robot-2.yaml";
  REQUIRE(fs::exists(example));
  CHECK(slurp(example).find((prefix / "share/tacit/shaper/spl.yaml").string()) !=
        std::string::npos);
  CHECK(run(q(prefix / "bin/tacitd") + " --config " + q(example) + " --check",
            dir.path / "check.log") == 0);
}

// load_shaper_profile on paths that are not profile files (the fuzz_daemon_config target's
// cases, docs/reliability.md): a directory must not load as the default profile (an empty
// document), and /dev/zero or a FIFO must not block the read. Each gives a ShaperProfileError at
// once.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/temp_dir.hpp"
#include "tacit/netem/profile.hpp"

using namespace tacit;

namespace {

namespace fs = std::filesystem;

using tacit::test::TempDir;

std::string load_error(const std::string& path) {
  try {
    load_shaper_profile(path);
  } catch (const ShaperProfileError& e) {
    CHECK(e.origin() == path);
    CHECK(e.line() == 0);
    return e.reason();
  }
  FAIL("no error for " << path);
  return {};
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

}  // namespace

TEST_CASE("load_shaper_profile refuses a directory instead of loading the defaults") {
  const TempDir dir;
  CHECK_THAT(load_error(dir.path.string()), Catch::Contains("not a regular file"));
  CHECK_THAT(load_error(dir.path.string() + "/."), Catch::Contains("not a regular file"));
}

TEST_CASE("load_shaper_profile refuses a device without reading it") {
  CHECK_THAT(load_error("/dev/zero"), Catch::Contains("not a regular file"));
  CHECK_THAT(load_error("/dev/null"), Catch::Contains("not a regular file"));
}

TEST_CASE("load_shaper_profile refuses a FIFO without opening it") {
  const TempDir dir;
  const fs::path fifo = dir.path / "profile.yaml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(load_error(fifo.string()), Catch::Contains("not a regular file"));
}

TEST_CASE("load_shaper_profile refuses a file over 1 MiB and loads one of exactly 1 MiB") {
  const TempDir dir;
  const std::string head = "budget: {packets: 5}\n#";
  const std::size_t mib = std::size_t{1} << 20;
  std::string text = head + std::string(mib - head.size() - 1, 'x') + "\n";
  REQUIRE(text.size() == mib);
  write_file(dir.path / "exact.yaml", text);
  CHECK(load_shaper_profile((dir.path / "exact.yaml").string()).budget.packets == 5);
  text.insert(text.size() - 1, "x");
  write_file(dir.path / "over.yaml", text);
  CHECK_THAT(load_error((dir.path / "over.yaml").string()), Catch::Contains("larger than 1048576"));
}

TEST_CASE("load_shaper_profile follows a symlink to a profile file") {
  const TempDir dir;
  write_file(dir.path / "real.yaml", "budget: {packets: 7}\n");
  fs::create_symlink(dir.path / "real.yaml", dir.path / "link.yaml");
  CHECK(load_shaper_profile((dir.path / "link.yaml").string()).budget.packets == 7);
  fs::create_directory_symlink(dir.path, dir.path / "dirlink.yaml");
  CHECK_THAT(load_error((dir.path / "dirlink.yaml").string()),
             Catch::Contains("not a regular file"));
}

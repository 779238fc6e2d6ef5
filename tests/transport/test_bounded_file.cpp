// read_bounded_file: the one bounded read behind load_daemon_config and load_shaper_profile
// (their own tests check the messages they build from it).
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/temp_dir.hpp"
#include "tacit/transport/bounded_file.hpp"

using namespace tacit;
namespace fs = std::filesystem;

namespace {

using tacit::test::TempDir;

std::string refusal(const std::string& path, std::size_t max) {
  try {
    read_bounded_file(path, max);
  } catch (const BoundedFileError& e) {
    return e.what();
  }
  return "";
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace

TEST_CASE("read_bounded_file returns a regular file up to the limit, byte for byte") {
  TempDir dir("bounded-file");
  const std::string text = std::string("a: 1\n") + '\0' + std::string(9000, 'x');
  write(dir.path / "f.yaml", text);
  CHECK(read_bounded_file((dir.path / "f.yaml").string(), text.size()) == text);
  fs::create_symlink(dir.path / "f.yaml", dir.path / "link.yaml");
  CHECK(read_bounded_file((dir.path / "link.yaml").string(), text.size()) == text);
  write(dir.path / "empty.yaml", "");
  CHECK(read_bounded_file((dir.path / "empty.yaml").string(), 0).empty());
  CHECK(refusal((dir.path / "f.yaml").string(), text.size() - 1) ==
        "larger than " + std::to_string(text.size() - 1) + " bytes");
}

TEST_CASE("read_bounded_file refuses what is not a regular file, without reading it") {
  TempDir dir("bounded-file");
  CHECK(refusal(dir.path.string(), 100) == "not a regular file (a directory or a device?)");
  CHECK(refusal("/dev/zero", 100) == "not a regular file (a directory or a device?)");
  const fs::path fifo = dir.path / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(refusal(fifo.string(), 100) == "not a regular file (a directory or a device?)");
  CHECK(refusal((dir.path / "missing.yaml").string(), 100) == "cannot open the file");
}

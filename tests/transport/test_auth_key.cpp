// Team key files: format, mode and owner checks, errors, fingerprint.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/temp_dir.hpp"
#include "tacit/transport/team_key.hpp"

using namespace tacit;
namespace fs = std::filesystem;

namespace {

const std::string kHex = "0102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f20";

/// A key file of `content` with `mode` in `dir`.
using tacit::test::TempDir;

fs::path write_key(const TempDir& dir, const std::string& name, const std::string& content,
                   mode_t mode) {
  const fs::path p = dir.write(name, content);
  REQUIRE(::chmod(p.c_str(), mode) == 0);
  return p;
}

std::string error_of(const std::string& path) {
  try {
    load_team_key(path);
  } catch (const TeamKeyError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("team key file with mode 0600 or 0400 is accepted") {
  TempDir dir("key");
  const TeamKey k = load_team_key(write_key(dir, "a.key", kHex + "\n", 0600));
  for (std::size_t i = 0; i < kTeamKeyBytes; ++i) CHECK(k.bytes[i] == i + 1);
  CHECK(load_team_key(write_key(dir, "b.key", kHex, 0400)).bytes == k.bytes);  // no newline
  std::string upper = kHex;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  CHECK(load_team_key(write_key(dir, "c.key", upper + "\n", 0600)).bytes == k.bytes);
  // A symlink is followed; the target's mode and owner count.
  fs::create_symlink(dir.path / "a.key", dir.path / "link.key");
  CHECK(load_team_key((dir.path / "link.key").string()).bytes == k.bytes);
}

TEST_CASE("team key file readable by others or group or executable is refused") {
  TempDir dir("key");
  for (mode_t mode : {0644, 0640, 0604, 0700, 0500, 0660, 0601, 04600}) {
    const std::string e = error_of(write_key(dir, "k.key", kHex + "\n", mode));
    INFO("mode " << std::oct << mode << ": " << e);
    CHECK(contains(e, "mode"));
    CHECK(contains(e, "chmod 600"));
  }
  CHECK(contains(error_of(write_key(dir, "k.key", kHex + "\n", 0644)), "mode 0644 refused"));
}

TEST_CASE("team key file missing or not a regular file is refused") {
  TempDir dir("key");
  const std::string missing = (dir.path / "nope.key").string();
  const std::string e = error_of(missing);
  CHECK(contains(e, "nope.key"));
  CHECK(contains(e, "No such file or directory"));
  CHECK(contains(error_of(dir.path.string()), "not a regular file"));
  const std::string fifo = (dir.path / "fifo.key").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(contains(error_of(fifo), "not a regular file"));  // and does not block
}

TEST_CASE("team key file of the wrong length or content is refused") {
  TempDir dir("key");
  CHECK(contains(error_of(write_key(dir, "short.key", kHex.substr(1) + "\n", 0600)),
                 "exactly 64 hex digits on one line, got 63 characters"));
  CHECK(contains(error_of(write_key(dir, "long.key", kHex + "0\n", 0600)), "got 65 characters"));
  CHECK(contains(error_of(write_key(dir, "empty.key", "", 0600)), "got 0 characters"));
  CHECK(contains(error_of(write_key(dir, "crlf.key", kHex + "\r\n", 0600)), "got 65 characters"));
  CHECK(
      contains(error_of(write_key(dir, "twolines.key", kHex + "\n\n", 0600)), "got 65 characters"));
  CHECK(contains(error_of(write_key(dir, "big.key", std::string(4096, 'a'), 0600)), "4096 bytes"));
  // 32 raw bytes are not the format.
  CHECK(contains(error_of(write_key(dir, "raw.key", std::string(32, '\x7f'), 0600)), "got 32"));
  std::string bad = kHex;
  bad[10] = 'g';
  const std::string e = error_of(write_key(dir, "bad.key", bad + "\n", 0600));
  CHECK(contains(e, "character 11 is not one"));
  CHECK_FALSE(contains(e, kHex.substr(0, 10)));  // the key text is never in a message
  CHECK(contains(error_of(write_key(dir, "zero.key", std::string(64, '0') + "\n", 0600)),
                 "all zeros"));
}

TEST_CASE("team key file owned by another user is refused") {
  if (::geteuid() != 0) {
    WARN("not root: cannot chown a file to another user; owner check not exercised");
    return;
  }
  TempDir dir("key");
  const fs::path p = write_key(dir, "other.key", kHex + "\n", 0600);
  REQUIRE(::chown(p.c_str(), 65534, 65534) == 0);
  CHECK(contains(error_of(p.string()), "owned by uid 65534"));
}

TEST_CASE("parse_team_key and the fingerprint") {
  const TeamKey k = parse_team_key(kHex);
  CHECK(k.bytes[31] == 0x20);
  // SHA-256("tacit team key fingerprint" ‖ key)[0..8], computed independently (Python hashlib).
  CHECK(team_key_fingerprint(k) == "f0c699a28c232f62");
  TeamKey other = k;
  other.bytes[0] ^= 1;
  CHECK(team_key_fingerprint(other) != team_key_fingerprint(k));
  CHECK_THROWS_AS(parse_team_key("abc"), TeamKeyError);
  CHECK_THROWS_AS(parse_team_key(kHex + " "), TeamKeyError);
  CHECK(parse_team_key(kHex + "\n").bytes == k.bytes);
  // Set-up code that catches TransportError catches key errors too.
  CHECK_THROWS_AS(parse_team_key(""), TransportError);
}

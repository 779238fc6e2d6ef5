#include "tacit/transport/team_key.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace tacit {

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// Closes a file descriptor on every path out.
struct FdGuard {
  int fd = -1;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
};

std::string mode_text(mode_t mode) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

TeamKey parse_or_throw(std::string_view text, const std::string& where) {
  if (!text.empty() && text.back() == '\n') text.remove_suffix(1);
  if (text.size() != 2 * kTeamKeyBytes)
    throw TeamKeyError(where + ": a team key is exactly 64 hex digits on one line, got " +
                       std::to_string(text.size()) + " characters");
  TeamKey key;
  bool all_zero = true;
  for (std::size_t i = 0; i < kTeamKeyBytes; ++i) {
    const int hi = hex_value(text[2 * i]);
    const int lo = hex_value(text[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      sodium_memzero(key.bytes.data(), key.bytes.size());
      throw TeamKeyError(where + ": a team key is hex digits only (0-9, a-f); character " +
                         std::to_string(hi < 0 ? 2 * i + 1 : 2 * i + 2) + " is not one");
    }
    key.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
    all_zero = all_zero && key.bytes[i] == 0;
  }
  if (all_zero) throw TeamKeyError(where + ": the team key is all zeros (refused)");
  return key;
}

}  // namespace

TeamKey parse_team_key(std::string_view text) {
  return parse_or_throw(text, "team key");
}

TeamKey load_team_key(const std::string& path) {
  const std::string where = "team key file '" + path + "'";
  FdGuard f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (f.fd < 0) throw TeamKeyError(where + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw TeamKeyError(where + ": cannot stat: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw TeamKeyError(where + ": not a regular file");
  if (st.st_uid != ::geteuid())
    throw TeamKeyError(where + ": owned by uid " + std::to_string(st.st_uid) +
                       ", not by this process's user (uid " + std::to_string(::geteuid()) + ")");
  const mode_t perm = st.st_mode & 07777;
  if (perm != 0600 && perm != 0400)
    throw TeamKeyError(where + ": mode " + mode_text(perm) +
                       " refused; the key must be readable by its owner only (chmod 600)");
  constexpr std::size_t kMaxFile = 2 * kTeamKeyBytes + 2;
  if (st.st_size > static_cast<off_t>(kMaxFile))
    throw TeamKeyError(where + ": " + std::to_string(st.st_size) +
                       " bytes; a team key file is 64 hex digits and one newline");
  char buf[kMaxFile + 1];
  std::size_t size = 0;
  while (size < sizeof buf) {
    const ssize_t n = ::read(f.fd, buf + size, sizeof buf - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      sodium_memzero(buf, sizeof buf);
      throw TeamKeyError(where + ": cannot read: " + std::strerror(errno));
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  try {
    TeamKey key = parse_or_throw(std::string_view(buf, size), where);
    sodium_memzero(buf, sizeof buf);
    return key;
  } catch (...) {
    sodium_memzero(buf, sizeof buf);
    throw;
  }
}

std::string team_key_fingerprint(const TeamKey& key) {
  static constexpr char kContext[] = "tacit team key fingerprint";
  if (sodium_init() < 0) throw TeamKeyError("team key: libsodium failed to initialise");
  crypto_hash_sha256_state state;
  crypto_hash_sha256_init(&state);
  crypto_hash_sha256_update(&state, reinterpret_cast<const unsigned char*>(kContext),
                            sizeof kContext - 1);
  crypto_hash_sha256_update(&state, key.bytes.data(), key.bytes.size());
  unsigned char digest[crypto_hash_sha256_BYTES];
  crypto_hash_sha256_final(&state, digest);
  char hex[17];
  sodium_bin2hex(hex, sizeof hex, digest, 8);
  return std::string(hex, 16);
}

}  // namespace tacit

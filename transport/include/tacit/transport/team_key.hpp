#pragma once
// The optional per-team key that authenticates team packets (AuthenticatedChannel).
//
// Key file format: exactly 64 hexadecimal characters (the 32 key bytes; upper or lower case) on
// one line, optionally followed by one "\n". Nothing else (no comments, no spaces). Make one with
//   umask 077 && openssl rand -hex 32 > team.key        (or: head -c32 /dev/urandom | xxd -p -c64)
//   chmod 600 team.key
// and copy the same file to every robot of the team (docs/reliability.md).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "tacit/transport/status.hpp"

namespace tacit {

inline constexpr std::size_t kTeamKeyBytes = 32;

/// A 32-byte team key. Plain data: copy it as little as you can and never log it (log
/// team_key_fingerprint() instead).
struct TeamKey {
  std::array<std::uint8_t, kTeamKeyBytes> bytes{};
};

/// A key file or key text that is refused; what() names the file and the reason.
class TeamKeyError : public TransportError {
 public:
  using TransportError::TransportError;
};

/// Parses the key text: 64 hex digits, optionally followed by one "\n". Throws TeamKeyError
/// for a wrong length, a non-hex character or an all-zero key (a likely mistake, e.g.
/// /dev/zero). The message never contains the key text.
TeamKey parse_team_key(std::string_view text);

/// Reads a key file. Refused (TeamKeyError) unless `path` names (after symlinks) a regular
/// file owned by the effective user with mode exactly 0600 or 0400 (no group/other bits, no
/// execute, no setuid/setgid/sticky), not bigger than 66 bytes, whose content parse_team_key()
/// accepts. A missing or unreadable file is refused with the errno text.
TeamKey load_team_key(const std::string& path);

/// First 8 bytes of SHA-256("tacit team key fingerprint" ‖ key) as 16 hex digits: safe to
/// log, equal on every robot that has the same key.
std::string team_key_fingerprint(const TeamKey& key);

}  // namespace tacit

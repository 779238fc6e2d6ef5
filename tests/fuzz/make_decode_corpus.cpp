// Writes the seed corpus of fuzz_decode_event: real encode_event() payloads (defaults, a typical
// event, every obstacle count 0..15 including the 128-byte maximum, saturated and extreme values,
// every game state, flag and reason) and a few broken ones (one per DecodeStatus reject reason).
// Usage: make_decode_corpus <output folder>. Deterministic (fixed values, no RNG).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "tacit/core/codec.hpp"

namespace {

using tacit::TeamEvent;

void write(const std::filesystem::path& dir, const std::string& name,
           const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(dir / name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", (dir / name).c_str());
    std::exit(1);
  }
}

TeamEvent typical(std::size_t obstacles) {
  TeamEvent e;
  e.sender = 3;
  e.stamp = 123.45;
  e.reasons = tacit::kReasonPeriodic | tacit::kReasonBallFound;
  e.pose = {{1.25, -0.5}, 1.5707963267948966};
  e.pose_confidence = 0.6;
  e.velocity = {0.25, -0.125};
  e.walk_target = {2.0, 1.0};
  e.role = 2;
  e.ball_valid = true;
  e.ball_position = {3.5, 0.75};
  e.ball_velocity = {-1.0, 0.5};
  e.ball_confidence = 0.2;
  e.ball_age = 0.5;
  for (std::size_t i = 0; i < obstacles; ++i) {
    const double k = static_cast<double>(i);
    e.obstacles.push_back({{-4.0 + 0.5 * k, 3.0 - 0.4 * k}, -3.0 + 0.4 * k, 0.05 + 0.06 * k});
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output folder>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);

  write(dir, "default", tacit::encode_event(TeamEvent{}));
  for (std::size_t n = 0; n <= tacit::kEventMaxObstacles; ++n)
    write(dir, "typical-obstacles-" + std::to_string(n), tacit::encode_event(typical(n)));
  // More obstacles than fit: the 15 most confident are kept (exactly 128 bytes).
  write(dir, "max-obstacles-from-20", tacit::encode_event(typical(20)));
  // max_bytes below 128: fewer obstacles.
  write(dir, "max-bytes-50", tacit::encode_event(typical(10), 50));

  TeamEvent hi = typical(15);
  const double inf = std::numeric_limits<double>::infinity();
  hi.sender = 255;
  hi.stamp = 1e12;
  hi.reasons = tacit::kCodecKnownReasons;
  hi.game_state = tacit::GameState::finished;
  hi.role = 127;
  hi.fallen = hi.penalized = hi.ball_valid = true;
  hi.pose = {{inf, -inf}, -3.141592653589793};
  hi.pose_confidence = 2.0;
  hi.velocity = {40.0, -40.0};
  hi.walk_target = {-inf, inf};
  hi.ball_position = {32.7675, -32.7685};
  hi.ball_velocity = {1e9, -1e9};
  hi.ball_confidence = -1.0;
  hi.ball_age = 1e6;
  for (auto& o : hi.obstacles) o.position = {100.0, -100.0};
  write(dir, "saturated-extremes", tacit::encode_event(hi));

  TeamEvent lo;
  lo.stamp = -5.0;
  lo.role = tacit::kNoRole;
  lo.ball_age = -1.0;
  lo.pose.heading = 3.141592653589793;
  write(dir, "negative-saturated", tacit::encode_event(lo));

  for (int s = 0; s <= static_cast<int>(tacit::GameState::finished); ++s) {
    TeamEvent e = typical(1);
    e.game_state = static_cast<tacit::GameState>(s);
    e.fallen = (s & 1) != 0;
    e.penalized = (s & 2) != 0;
    e.reasons = static_cast<std::uint16_t>(1u << s);
    write(dir, "game-state-" + std::to_string(s), tacit::encode_event(e));
  }

  // Broken payloads, one per reject reason (from a valid 2-obstacle payload).
  const std::vector<std::uint8_t> good = tacit::encode_event(typical(2));
  auto broken = [&](const std::string& name, auto edit) {
    std::vector<std::uint8_t> b = good;
    edit(b);
    write(dir, "broken-" + name, b);
  };
  broken("empty", [](auto& b) { b.clear(); });
  broken("truncated-header", [](auto& b) { b.resize(20); });
  broken("truncated-obstacle", [](auto& b) { b.pop_back(); });
  broken("bad-version", [](auto& b) { b[0] = 2; });
  broken("bad-length", [](auto& b) { b.resize(129, 0); });
  broken("obstacle-count-16", [](auto& b) { b[37] = 16; });
  broken("trailing-byte", [](auto& b) { b.push_back(0); });
  broken("unknown-reason-bit", [](auto& b) { b[7] = 0x80; });
  broken("game-state-5", [](auto& b) { b[8] = 5; });
  broken("role-minus-2", [](auto& b) { b[9] = 0xFE; });
  broken("unknown-flag", [](auto& b) { b[10] = 0x08; });
  return 0;
}

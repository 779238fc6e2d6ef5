#pragma once
// splitmix64 (Steele, Lea & Flood; Vigna's reference constants): the 64-bit mixer tacit seeds its
// generator with (tacit/core/rng.hpp), derives independent seeds from, and hashes with.
#include <cstdint>

namespace tacit {

/// splitmix64's finaliser: a bijective 64-bit mix (every input bit affects every output bit).
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// One step of splitmix64: advances `state` by the golden-ratio increment and returns the mixed
/// result (the sequence from state 0 starts 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4).
constexpr std::uint64_t splitmix64_next(std::uint64_t& state) {
  return splitmix64_mix(state += 0x9e3779b97f4a7c15ULL);
}

/// Folds `value` into the running hash `hash` (order-dependent): the golden-ratio combine, then
/// splitmix64's finaliser, so every bit of both reaches every bit of the result.
constexpr std::uint64_t hash_combine(std::uint64_t hash, std::uint64_t value) {
  return splitmix64_mix(hash ^ (value + 0x9e3779b97f4a7c15ULL + (hash << 6) + (hash >> 2)));
}

}  // namespace tacit

#include "tacit/netem/rng.hpp"

#include <cmath>
#include <numbers>

namespace tacit {

std::uint64_t splitmix64_next(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t derive_stream_seed(std::uint64_t seed, std::uint64_t stream_id) {
  std::uint64_t a = seed;
  const std::uint64_t mixed_seed = splitmix64_next(a);
  std::uint64_t b = stream_id ^ 0xD1B54A32D192ED03ULL;
  const std::uint64_t mixed_id = splitmix64_next(b);
  std::uint64_t c = mixed_seed ^ (mixed_id * 0x9E3779B97F4A7C15ULL);
  return splitmix64_next(c);
}

namespace {
inline std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}
}  // namespace

Xoshiro256ss::Xoshiro256ss(std::uint64_t seed) {
  std::uint64_t sm = seed;
  for (auto& s : s_) s = splitmix64_next(sm);
  // splitmix64 never yields four zero words from one seed, but keep the invariant explicit.
  if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0) s_[0] = 1;
}

Xoshiro256ss::Xoshiro256ss(const std::array<std::uint64_t, 4>& state) {
  for (std::size_t i = 0; i < 4; ++i) s_[i] = state[i];
  if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0) s_[0] = 1;
}

std::uint64_t Xoshiro256ss::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double uniform01(Xoshiro256ss& rng) {
  return static_cast<double>(rng.next() >> 11) * 0x1.0p-53;
}

std::uint64_t uniform_below(Xoshiro256ss& rng, std::uint64_t n) {
  if (n == 0) return 0;
  // Reject the lowest (2^64 mod n) values so every residue is equally likely.
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t r = rng.next();
    if (r >= threshold) return r % n;
  }
}

bool bernoulli(Xoshiro256ss& rng, double p) {
  return uniform01(rng) < p;
}

double standard_normal(Xoshiro256ss& rng) {
  // u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double pareto_unit(Xoshiro256ss& rng, double shape) {
  const double u = 1.0 - uniform01(rng);  // (0, 1]
  return std::pow(u, -1.0 / shape);
}

}  // namespace tacit

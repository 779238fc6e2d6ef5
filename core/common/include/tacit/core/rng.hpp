#pragma once
// tacit::Rng: the project's one pseudo-random generator (xoshiro256** 1.0 by Blackman & Vigna,
// seeded through splitmix64). Every random decision in tacit (the world model's filters, the
// shaper's loss, delay, duplicate and corrupt draws, the simulator) takes an `Rng&`, so one seed
// reproduces a whole run on every platform: the integer sequence is fully specified here (unlike
// std::mt19937 + std::normal_distribution, whose distributions are implementation-defined).
// normal() uses the Box-Muller transform with std::log/std::sqrt/std::cos; those are correctly
// rounded or nearly so on glibc, so real-valued draws are reproducible bit-for-bit on the same
// libm. Header-only, so that netem can use it without linking any of core.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "tacit/core/splitmix64.hpp"

namespace tacit {

class Rng {
 public:
  using result_type = std::uint64_t;

  /// Seeds the 256-bit state from `seed` with splitmix64 (any seed, including 0, is fine).
  explicit Rng(std::uint64_t seed = 0x7AC17ULL) { reseed(seed); }

  /// A generator at an explicit xoshiro256** state (the reference test vectors). The all-zero
  /// state, a fixed point of xoshiro, is replaced by {1, 0, 0, 0}.
  static Rng from_state(const std::array<std::uint64_t, 4>& state) {
    Rng r;
    for (std::size_t i = 0; i < 4; ++i) r.s_[i] = state[i];
    if ((r.s_[0] | r.s_[1] | r.s_[2] | r.s_[3]) == 0) r.s_[0] = 1;
    return r;
  }

  /// Restarts the sequence from `seed`.
  void reseed(std::uint64_t seed) {
    // Four splitmix64 outputs of one seed are never all zero (splitmix64_mix is a bijection of
    // four distinct inputs), so the state is always valid.
    std::uint64_t x = seed;
    for (auto& s : s_) s = splitmix64_next(x);
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  /// Next 64 random bits (satisfies UniformRandomBitGenerator, so it works with std::shuffle).
  result_type operator()() { return next(); }

  /// Uniform double in [0, 1) with 53 random bits.
  /// (next() >> 11 < 2^53 converts exactly through int64, the cheaper conversion.)
  double uniform() {
    return static_cast<double>(static_cast<std::int64_t>(next() >> 11)) * 0x1.0p-53;
  }

  /// Uniform double in [lo, hi). Precondition: lo <= hi, both finite; otherwise throws
  /// std::invalid_argument.
  double uniform(double lo, double hi) {
    if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
      throw std::invalid_argument("Rng::uniform: need finite lo <= hi");
    }
    return lo + (hi - lo) * uniform();
  }

  /// True with probability p (p <= 0: never, p >= 1: always). Always consumes exactly one draw,
  /// so the position in the sequence does not depend on p.
  bool bernoulli(double p) { return uniform() < p; }

  /// Uniform integer in [0, n) without modulo bias (rejection sampling). Throws
  /// std::invalid_argument if n == 0.
  std::uint64_t uniform_int(std::uint64_t n) {
    if (n == 0) throw std::invalid_argument("Rng::uniform_int: n must be > 0");
    const std::uint64_t limit = max() - max() % n;  // largest multiple of n (exclusive bound)
    std::uint64_t x = next();
    while (x >= limit) x = next();
    return x % n;
  }

  /// Standard normal draw (Box-Muller, two uniforms per draw, no cached spare).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

  /// Normal draw with the given mean and standard deviation. Precondition: stddev >= 0 and
  /// finite; otherwise throws std::invalid_argument. stddev == 0 returns `mean` (still consumes
  /// two uniforms, so the sequence does not depend on the value of stddev).
  double normal(double mean, double stddev) {
    if (!(stddev >= 0.0) || !std::isfinite(stddev)) {
      throw std::invalid_argument("Rng::normal: stddev must be finite and >= 0");
    }
    return mean + stddev * normal();
  }

  /// Advances the state by 2^128 draws (the reference xoshiro256 jump): use it to derive
  /// non-overlapping streams, e.g. one per simulated robot.
  void jump() {
    static constexpr std::uint64_t kJump[] = {0x180ec6d33cfd0abaULL, 0xd5a61266f0c9392cULL,
                                              0xa9582618e03fc9aaULL, 0x39abdc4529b1661cULL};
    std::uint64_t t[4] = {0, 0, 0, 0};
    for (std::uint64_t j : kJump) {
      for (int b = 0; b < 64; ++b) {
        if (j & (std::uint64_t{1} << b)) {
          for (int i = 0; i < 4; ++i) t[i] ^= s_[i];
        }
        next();
      }
    }
    for (int i = 0; i < 4; ++i) s_[i] = t[i];
  }

  /// Returns a generator for an independent stream: a copy of this one jumped `index + 1`
  /// times. This generator is not modified.
  Rng stream(unsigned index) const {
    Rng r = *this;
    for (unsigned i = 0; i <= index; ++i) r.jump();
    return r;
  }

  bool operator==(const Rng&) const = default;

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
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

  std::uint64_t s_[4];
};

}  // namespace tacit

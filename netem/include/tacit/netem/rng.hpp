#pragma once
// The shaper's own portable random numbers: splitmix64 (seeding, stream derivation) and
// xoshiro256** (the generator), with hand-written transforms (uniform, normal via Box–Muller,
// Pareto). Nothing here uses <random>'s distributions, so a seed gives the same decisions with
// every standard library and compiler.
#include <array>
#include <cstdint>

namespace tacit {

/// One step of splitmix64: advances `state` and returns the next 64-bit output.
std::uint64_t splitmix64_next(std::uint64_t& state);

/// Seed of an independent stream, a pure function of (seed, stream_id). Different stream ids give
/// statistically unrelated streams (both are mixed through splitmix64).
std::uint64_t derive_stream_seed(std::uint64_t seed, std::uint64_t stream_id);

/// xoshiro256** 1.0 (Blackman & Vigna), seeded by expanding a 64-bit seed with splitmix64.
class Xoshiro256ss {
 public:
  explicit Xoshiro256ss(std::uint64_t seed = 0);
  /// Starts from an explicit state (reference test vectors). An all-zero state is invalid for
  /// xoshiro and is replaced by {1, 0, 0, 0}.
  explicit Xoshiro256ss(const std::array<std::uint64_t, 4>& state);
  /// Next 64 uniformly distributed bits.
  std::uint64_t next();

 private:
  std::uint64_t s_[4];
};

/// Uniform double in [0, 1) with 53 random bits.
double uniform01(Xoshiro256ss& rng);

/// Uniform integer in [0, n); n == 0 returns 0. Unbiased (rejection sampling).
std::uint64_t uniform_below(Xoshiro256ss& rng, std::uint64_t n);

/// True with probability p (p <= 0: never draws true, p >= 1: always). Always consumes exactly
/// one draw so a stream's position does not depend on p.
bool bernoulli(Xoshiro256ss& rng, double p);

/// Standard normal N(0, 1) by the Box–Muller transform. Consumes exactly two draws (the second
/// value of the pair is discarded, so the stream position is one pair per call).
double standard_normal(Xoshiro256ss& rng);

/// Pareto with scale x_m = 1 and the given shape α (> 0): x = (1 − u)^(−1/α), u ∈ [0, 1).
/// Returns values >= 1. Consumes one draw.
double pareto_unit(Xoshiro256ss& rng, double shape);

}  // namespace tacit

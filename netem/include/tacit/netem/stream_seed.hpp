#pragma once
// Seeds of the shaper's independent random streams (one tacit::Rng per link and decision kind),
// so that a seed gives the same decisions with every standard library and compiler.
#include <cstdint>

namespace tacit {

/// Seed of an independent stream, a pure function of (seed, stream_id). Different stream ids give
/// statistically unrelated streams (both are mixed through splitmix64).
std::uint64_t derive_stream_seed(std::uint64_t seed, std::uint64_t stream_id);

}  // namespace tacit

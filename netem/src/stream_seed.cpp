#include "tacit/netem/stream_seed.hpp"

#include "tacit/core/splitmix64.hpp"

namespace tacit {

std::uint64_t derive_stream_seed(std::uint64_t seed, std::uint64_t stream_id) {
  std::uint64_t a = seed;
  const std::uint64_t mixed_seed = splitmix64_next(a);
  std::uint64_t b = stream_id ^ 0xD1B54A32D192ED03ULL;
  const std::uint64_t mixed_id = splitmix64_next(b);
  std::uint64_t c = mixed_seed ^ (mixed_id * 0x9E3779B97F4A7C15ULL);
  return splitmix64_next(c);
}

}  // namespace tacit

#pragma once
// Delay of one packet: constant + jitter term drawn from the configured distribution.
#include "tacit/core/rng.hpp"
#include "tacit/netem/profile.hpp"

namespace tacit {

/// Pareto with scale x_m = 1 and the given shape α (> 0): x = (1 − u)^(−1/α), u ∈ [0, 1).
/// Returns values >= 1. Consumes one draw.
double pareto_unit(Rng& rng, double shape);

/// A jitter term with mean 0 in units of DelayParams::jitter_ns:
///  - uniform: U(−1, 1) (standard deviation 1/√3; netem's table-less jitter);
///  - normal: N(0, 1) by Box–Muller;
///  - pareto: Pareto(x_m = 1, α = shape) standardised to mean 0 and standard deviation 1,
///    i.e. (X − α/(α−1)) / sqrt(α/((α−1)²(α−2))); bounded below, heavy right tail;
///  - paretonormal: netem's table mix 0.25·z(u) + 0.75·p(u) of the *same* uniform u, where z is
///    the standard normal quantile and p the standardised Pareto quantile; mean 0, standard
///    deviation slightly below 1 (the two are comonotone but not linearly related).
/// Preconditions: shape > 2. Consumes one draw (uniform, pareto, paretonormal) or two (normal).
double draw_standard_jitter(DelayDistribution distribution, double shape, Rng& rng);

/// constant + jitter·draw_standard_jitter(), rounded to ns and clamped at 0. No draw at all when
/// jitter_ns == 0. Preconditions: params passed validate_shaper_profile().
TimeNs draw_delay(const DelayParams& params, Rng& rng);

}  // namespace tacit

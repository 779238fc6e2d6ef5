#include "tacit/netem/delay_model.hpp"

#include <boost/math/special_functions/erf.hpp>
#include <cmath>

namespace tacit {

namespace {

/// Pareto(x_m = 1, α = shape) value x standardised to mean 0, standard deviation 1.
double standardise_pareto(double x, double shape) {
  const double mean = shape / (shape - 1.0);
  const double sd = std::sqrt(shape / ((shape - 1.0) * (shape - 1.0) * (shape - 2.0)));
  return (x - mean) / sd;
}

/// Standardised Pareto quantile at u ∈ [0, 1).
double standard_pareto_quantile(double u, double shape) {
  return standardise_pareto(std::pow(1.0 - u, -1.0 / shape), shape);
}

/// Standard normal quantile at u ∈ (0, 1) (Boost.Math, deterministic, no <random>).
double normal_quantile(double u) {
  // Keep u strictly inside (0, 1): erf_inv(±1) is infinite.
  constexpr double kEps = 0x1.0p-53;
  if (u < kEps) u = kEps;
  if (u > 1.0 - kEps) u = 1.0 - kEps;
  return std::sqrt(2.0) * boost::math::erf_inv(2.0 * u - 1.0);
}

}  // namespace

double pareto_unit(Rng& rng, double shape) {
  const double u = 1.0 - rng.uniform();  // (0, 1]
  return std::pow(u, -1.0 / shape);
}

double draw_standard_jitter(DelayDistribution distribution, double shape, Rng& rng) {
  switch (distribution) {
    case DelayDistribution::uniform:
      return 2.0 * rng.uniform() - 1.0;
    case DelayDistribution::normal:
      return rng.normal();
    case DelayDistribution::pareto:
      return standardise_pareto(pareto_unit(rng, shape), shape);
    case DelayDistribution::paretonormal: {
      const double u = rng.uniform();
      return 0.25 * normal_quantile(u) + 0.75 * standard_pareto_quantile(u, shape);
    }
  }
  return 0.0;
}

TimeNs draw_delay(const DelayParams& params, Rng& rng) {
  if (params.jitter_ns == 0) return params.constant_ns;
  const double jitter = draw_standard_jitter(params.distribution, params.pareto_shape, rng) *
                        static_cast<double>(params.jitter_ns);
  const double total = static_cast<double>(params.constant_ns) + jitter;
  if (!(total > 0.0)) return 0;
  // Upper bound keeps the sum far from overflow even for an extreme Pareto tail.
  constexpr double kMax = 1e15;  // about 11.6 days
  return static_cast<TimeNs>(std::llround(total < kMax ? total : kMax));
}

}  // namespace tacit

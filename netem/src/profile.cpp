#include <cmath>
#include <string>

#include "tacit/netem/profile.hpp"

namespace tacit {

namespace {

std::string format_error(const std::string& origin, int line, const std::string& key,
                         const std::string& reason) {
  std::string out = origin;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!key.empty()) out += "key '" + key + "': ";
  out += reason;
  return out;
}

void check_probability(double v, const std::string& origin, const std::string& key) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0)
    throw ShaperProfileError(origin, 0, key,
                             "probability " + std::to_string(v) + " is outside [0, 1]");
}

void validate_loss(const LossParams& loss, const std::string& origin, const std::string& at) {
  check_probability(loss.probability, origin, at + ".probability");
  const auto& ge = loss.gilbert_elliott;
  check_probability(ge.p, origin, at + ".p");
  check_probability(ge.r, origin, at + ".r");
  check_probability(ge.one_minus_h, origin, at + ".one_minus_h");
  check_probability(ge.one_minus_k, origin, at + ".one_minus_k");
  const auto& fs = loss.four_state;
  check_probability(fs.p13, origin, at + ".p13");
  check_probability(fs.p31, origin, at + ".p31");
  check_probability(fs.p32, origin, at + ".p32");
  check_probability(fs.p23, origin, at + ".p23");
  check_probability(fs.p14, origin, at + ".p14");
  if (loss.model == LossModel::four_state) {
    if (fs.p13 + fs.p14 > 1.0 + 1e-12)
      throw ShaperProfileError(origin, 0, at + ".p14",
                               "p13 + p14 must not exceed 1 (both leave state 1)");
    if (fs.p31 + fs.p32 > 1.0 + 1e-12)
      throw ShaperProfileError(origin, 0, at + ".p32",
                               "p31 + p32 must not exceed 1 (both leave state 3)");
  }
}

constexpr TimeNs kMaxDelayNs = TimeNs{3600} * 1'000'000'000;  // one hour: no overflow anywhere

void validate_delay(const DelayParams& d, const std::string& origin, const std::string& at) {
  if (d.constant_ns < 0 || d.constant_ns > kMaxDelayNs)
    throw ShaperProfileError(origin, 0, at + ".constant_ms", "delay must be in [0, 3600 s]");
  if (d.jitter_ns < 0 || d.jitter_ns > kMaxDelayNs)
    throw ShaperProfileError(origin, 0, at + ".jitter_ms", "jitter must be in [0, 3600 s]");
  if (!std::isfinite(d.pareto_shape) || d.pareto_shape <= 2.0)
    throw ShaperProfileError(
        origin, 0, at + ".pareto_shape",
        "shape must be > 2 (finite variance), got " + std::to_string(d.pareto_shape));
}

void validate_partitions(const std::vector<PartitionLink>& links, const std::string& origin,
                         const std::string& at) {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].from == links[i].to)
      throw ShaperProfileError(origin, 0, at + "[" + std::to_string(i) + "]",
                               "a robot cannot be partitioned from itself (from == to == " +
                                   std::to_string(links[i].from) + ")");
  }
}

}  // namespace

ShaperProfileError::ShaperProfileError(std::string origin, int line, std::string key,
                                       std::string reason)
    : std::runtime_error(format_error(origin, line, key, reason)),
      origin_(std::move(origin)),
      line_(line),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

void validate_shaper_profile(const ShaperProfile& p, const std::string& origin) {
  if (p.size.limit_bytes < 1 || p.size.limit_bytes > kMaxTeamPayload)
    throw ShaperProfileError(origin, 0, "size.limit_bytes",
                             "must be in [1, " + std::to_string(kMaxTeamPayload) + "], got " +
                                 std::to_string(p.size.limit_bytes));
  if (p.queue_limit < 1 || p.queue_limit > 1'000'000)
    throw ShaperProfileError(origin, 0, "queue_limit", "must be in [1, 1000000]");
  if (p.rate.bytes_per_second > 1'000'000'000'000ULL)
    throw ShaperProfileError(origin, 0, "rate.bytes_per_second",
                             "must be at most 1e12 (0: unlimited)");
  if (p.rate.overhead_bytes > 65535)
    throw ShaperProfileError(origin, 0, "rate.overhead_bytes", "must be in [0, 65535]");
  validate_loss(p.impairments.loss, origin, "loss");
  validate_delay(p.impairments.delay, origin, "delay");
  check_probability(p.impairments.duplicate_probability, origin, "duplicate");
  check_probability(p.impairments.corrupt_probability, origin, "corrupt");
  validate_partitions(p.impairments.partitions, origin, "partitions");
  for (std::size_t i = 0; i < p.phases.size(); ++i) {
    const ShaperPhase& ph = p.phases[i];
    const std::string at = "phases[" + std::to_string(i) + "]";
    if (ph.start_ns < 0)
      throw ShaperProfileError(origin, 0, at + ".start_s", "must not be negative");
    if (i > 0 && ph.start_ns <= p.phases[i - 1].start_ns)
      throw ShaperProfileError(origin, 0, at + ".start_s",
                               "phases must start at strictly increasing times");
    if (ph.loss) validate_loss(*ph.loss, origin, at + ".loss");
    if (ph.delay) validate_delay(*ph.delay, origin, at + ".delay");
    if (ph.duplicate_probability)
      check_probability(*ph.duplicate_probability, origin, at + ".duplicate");
    if (ph.corrupt_probability) check_probability(*ph.corrupt_probability, origin, at + ".corrupt");
    if (ph.partitions) validate_partitions(*ph.partitions, origin, at + ".partitions");
  }
}

int phase_index_at(const ShaperProfile& profile, TimeNs elapsed_ns) {
  if (elapsed_ns < 0) elapsed_ns = 0;
  int index = -1;
  for (std::size_t i = 0; i < profile.phases.size(); ++i) {
    if (profile.phases[i].start_ns <= elapsed_ns)
      index = static_cast<int>(i);
    else
      break;
  }
  return index;
}

ImpairmentParams impairments_at(const ShaperProfile& profile, TimeNs elapsed_ns) {
  ImpairmentParams out = profile.impairments;
  const int index = phase_index_at(profile, elapsed_ns);
  if (index < 0) return out;
  const ShaperPhase& ph = profile.phases[static_cast<std::size_t>(index)];
  if (ph.loss) out.loss = *ph.loss;
  if (ph.delay) out.delay = *ph.delay;
  if (ph.duplicate_probability) out.duplicate_probability = *ph.duplicate_probability;
  if (ph.corrupt_probability) out.corrupt_probability = *ph.corrupt_probability;
  if (ph.partitions) out.partitions = *ph.partitions;
  return out;
}

const char* to_string(LossModel m) {
  switch (m) {
    case LossModel::none:
      return "none";
    case LossModel::bernoulli:
      return "bernoulli";
    case LossModel::gilbert_elliott:
      return "gilbert_elliott";
    case LossModel::four_state:
      return "four_state";
  }
  return "unknown";
}

const char* to_string(LossSide s) {
  switch (s) {
    case LossSide::receiver:
      return "receiver";
    case LossSide::sender:
      return "sender";
  }
  return "unknown";
}

const char* to_string(DelayDistribution d) {
  switch (d) {
    case DelayDistribution::uniform:
      return "uniform";
    case DelayDistribution::normal:
      return "normal";
    case DelayDistribution::pareto:
      return "pareto";
    case DelayDistribution::paretonormal:
      return "paretonormal";
  }
  return "unknown";
}

const char* to_string(OversizePolicy p) {
  switch (p) {
    case OversizePolicy::refuse:
      return "refuse";
    case OversizePolicy::truncate:
      return "truncate";
  }
  return "unknown";
}

}  // namespace tacit

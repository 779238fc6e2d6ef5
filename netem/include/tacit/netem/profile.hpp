#pragma once
// ShaperProfile: every parameter of the netem shaper in one plain struct, plus its YAML loader.
// Defaults are a clean channel with the RoboCup SPL limits: team budget 1200 packets per match,
// payload limit 128 bytes, oversized payloads refused. docs/shaper.md lists every parameter with
// its unit, default and range, and the YAML spelling.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tacit/transport/clock.hpp"
#include "tacit/transport/packet.hpp"

namespace tacit {

/// Which loss process decides whether a packet is lost.
enum class LossModel : std::uint8_t {
  none,             ///< nothing is lost by a model (partitions still apply)
  bernoulli,        ///< independent loss with LossParams::probability
  gilbert_elliott,  ///< Linux netem "loss gemodel p r 1-h 1-k"
  four_state,       ///< Linux netem "loss state p13 p31 p32 p23 p14" (GI 4-state Markov model)
};

/// Where the loss process draws (a broadcast radio: each receiver loses independently).
enum class LossSide : std::uint8_t {
  receiver,  ///< each receiving shaper draws per packet, per link (sender -> me)
  sender,    ///< the sending shaper draws once per packet; a loss means nobody hears it
};

/// Distribution of the jitter term of the delay.
enum class DelayDistribution : std::uint8_t {
  uniform,  ///< uniform in [-jitter, +jitter] (netem's default without a table)
  normal,   ///< normal, standard deviation = jitter
  pareto,   ///< Pareto with shape DelayParams::pareto_shape, shifted/scaled to mean 0, sd = jitter
  paretonormal,  ///< netem's mix 0.25·normal + 0.75·pareto of the same quantile (see docs)
};

/// What the shaper does with a payload over SizeParams::limit_bytes.
enum class OversizePolicy : std::uint8_t {
  refuse,    ///< publish returns TransportStatus::payload_too_large, nothing is sent
  truncate,  ///< the payload is cut to the limit and kPacketTruncated is set in TeamPacket::flags
};

/// Gilbert–Elliott parameters with netem's meaning (tc-netem "gemodel p r 1-h 1-k").
/// State good/bad; p = P(good→bad), r = P(bad→good), 1−h = P(loss | bad), 1−k = P(loss | good).
/// netem's defaults when only p is given: r = 1, 1−h = 1, 1−k = 0. All in [0, 1].
struct GilbertElliottParams {
  double p = 0.0;
  double r = 1.0;
  double one_minus_h = 1.0;
  double one_minus_k = 0.0;
};

/// netem's 4-state Markov model (tc-netem "loss state p13 p31 p32 p23 p14"), states:
/// 1 = packet received in a gap period, 2 = received within a burst, 3 = lost within a burst,
/// 4 = isolated loss within a gap. pij = P(i→j). Defaults are netem's when only p13 is given
/// (p31 = 1 − p13 is applied by the YAML loader; in code set it yourself). Constraints:
/// p13 + p14 <= 1, p31 + p32 <= 1, every value in [0, 1].
struct FourStateParams {
  double p13 = 0.0;
  double p31 = 1.0;
  double p32 = 0.0;
  double p23 = 1.0;
  double p14 = 0.0;
};

struct LossParams {
  LossModel model = LossModel::none;
  LossSide side = LossSide::receiver;
  double probability = 0.0;  ///< bernoulli: P(loss) in [0, 1]
  GilbertElliottParams gilbert_elliott;
  FourStateParams four_state;
};

/// Delay of every packet: constant + jitter term, clamped at 0 (receiver side, see docs).
struct DelayParams {
  TimeNs constant_ns = 0;  ///< >= 0
  TimeNs jitter_ns = 0;    ///< >= 0; uniform: half-width; normal/pareto: standard deviation
  DelayDistribution distribution = DelayDistribution::uniform;
  double pareto_shape = 3.0;  ///< α > 2 (finite variance); used by pareto and paretonormal
  /// true: packets of one sender may overtake each other (netem's behaviour with jitter).
  /// false: a packet is never released before an earlier one from the same sender.
  bool reorder = true;
};

/// One cut link: robot `to` does not hear robot `from` (same team channel).
struct PartitionLink {
  std::uint16_t from = 0;
  std::uint16_t to = 0;
  bool operator==(const PartitionLink&) const = default;
};

/// The parameters a phase may override.
struct ImpairmentParams {
  LossParams loss;
  DelayParams delay;
  double duplicate_probability = 0.0;     ///< [0, 1], per received packet (receiver side)
  double corrupt_probability = 0.0;       ///< [0, 1], per delivered copy: one random bit flipped
  std::vector<PartitionLink> partitions;  ///< unreachable (from, to) pairs; each robot uses its row
};

/// A period of the schedule: from start_ns (relative to the shaper's first clock reading) until
/// the next phase starts. Every field that is set replaces the base profile's value (not the
/// previous phase's); unset fields keep the base value.
struct ShaperPhase {
  TimeNs start_ns = 0;  ///< >= 0, strictly increasing over the list
  std::string name;     ///< label for logs, may be empty
  std::optional<LossParams> loss;
  std::optional<DelayParams> delay;
  std::optional<double> duplicate_probability;
  std::optional<double> corrupt_probability;
  std::optional<std::vector<PartitionLink>> partitions;
};

/// RoboCup SPL: packets per team per match, counted as the GameController does.
struct ShaperBudget {
  bool enabled = true;           ///< false: unlimited (the "perfect communication" lower bound)
  std::uint64_t packets = 1200;  ///< >= 0 (0: every send is refused while enabled)
};

struct SizeParams {
  std::size_t limit_bytes = kMaxTeamPayload;  ///< 1..kMaxTeamPayload
  OversizePolicy oversize = OversizePolicy::refuse;
};

/// Serialisation time of the radio (sender side): a packet of n payload bytes occupies the link
/// for (n + overhead_bytes) / bytes_per_second seconds.
struct RateParams {
  std::uint64_t bytes_per_second = 0;  ///< 0: unlimited
  std::uint32_t overhead_bytes = 0;    ///< per-packet overhead (headers of the radio), >= 0
};

/// Every parameter of the shaper. Default-constructed: clean channel, budget 1200, size limit
/// 128, refuse oversize.
struct ShaperProfile {
  ShaperBudget budget;
  SizeParams size;
  RateParams rate;
  /// Packets the send queue holds (rate limit); a send beyond returns queue_full. Also bounds
  /// the receiver's delay line (beyond: counted receive_queue_overflow, dropped). >= 1.
  std::size_t queue_limit = 1000;
  ImpairmentParams impairments;     ///< base values, in force outside any phase
  std::vector<ShaperPhase> phases;  ///< schedule over time; empty: base values forever
};

/// A profile that cannot be used. what() = "<origin>:<line>: <key>: <reason>"; line 0 when no
/// line applies (e.g. a profile built in code, or a file that cannot be opened).
class ShaperProfileError : public std::runtime_error {
 public:
  ShaperProfileError(std::string origin, int line, std::string key, std::string reason);
  const std::string& origin() const { return origin_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string origin_;
  int line_;
  std::string key_;
  std::string reason_;
};

/// Parses a YAML profile. `origin` names the source in error messages (a path, "<inline>").
/// Every key is optional; unknown keys, wrong types (e.g. a string where a number is expected,
/// a list where a map is expected), non-finite numbers and out-of-range values throw
/// ShaperProfileError with origin, line (1-based), key path ("loss.probability") and reason.
/// The result has passed validate_shaper_profile().
ShaperProfile parse_shaper_profile(const std::string& yaml_text, const std::string& origin);

/// Reads and parses a YAML file; throws ShaperProfileError (line 0) if it cannot be read, is not
/// a regular file (a directory, a device, a FIFO: symlinks are followed) or is over 1 MiB.
ShaperProfile load_shaper_profile(const std::string& path);

/// Checks every range of a profile built in code. Throws ShaperProfileError naming the first bad
/// field (key path as in YAML, line 0). Returns normally when the profile is usable.
void validate_shaper_profile(const ShaperProfile& profile, const std::string& origin = "<profile>");

/// Index of the phase in force `elapsed_ns` after the shaper's start, or -1 for the base
/// values (before the first phase, or no phases). Negative elapsed counts as 0.
int phase_index_at(const ShaperProfile& profile, TimeNs elapsed_ns);

/// The impairments in force `elapsed_ns` after the shaper's start (base overridden by the phase).
ImpairmentParams impairments_at(const ShaperProfile& profile, TimeNs elapsed_ns);

const char* to_string(LossModel m);
const char* to_string(LossSide s);
const char* to_string(DelayDistribution d);
const char* to_string(OversizePolicy p);

}  // namespace tacit

#pragma once
// Rate-limited log of samples the DDS vendor dropped because they did not deserialize.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace tacit {

/// At most one log line per channel in this period about samples that did not deserialize.
inline constexpr std::chrono::seconds kDeserializeLogPeriod{10};

/// Logs, rate-limited, that the vendor dropped samples of a topic because they did not
/// deserialize as tacit's type (a writer of a wider type of the same name, or malformed data).
/// The transport only counts them (ChannelCounters / LocalCounters::deserialize_failed; it does
/// not log, and the Cyclone backend keeps Cyclone's own line per sample off stderr); the status
/// and the statistics file carry the count as packet.deserialize_failed and
/// perception.deserialize_failed.
class DeserializeFailureLog {
 public:
  /// `topic`: how the line names it, e.g. "team topic tacit_team".
  explicit DeserializeFailureLog(std::string topic) : topic_(std::move(topic)) {}

  /// `total`: the channel's count now. Logs the samples since the last line, with the total, if
  /// there are any and no line was logged in the last kDeserializeLogPeriod.
  void update(std::uint64_t total, std::chrono::steady_clock::time_point now);

 private:
  std::string topic_;
  std::uint64_t logged_ = 0;
  std::optional<std::chrono::steady_clock::time_point> last_;
};

}  // namespace tacit

#include "deserialize_failure_log.hpp"

#include <spdlog/spdlog.h>

namespace tacit {

void DeserializeFailureLog::update(std::uint64_t total, std::chrono::steady_clock::time_point now) {
  if (total <= logged_) return;
  if (last_ && now - *last_ < kDeserializeLogPeriod) return;
  spdlog::warn(
      "{} samples of the {} did not deserialize ({} so far): dropped by the DDS vendor (a "
      "writer with a wider type of the same name, or malformed data)",
      total - logged_, topic_, total);
  logged_ = total;
  last_ = now;
}

}  // namespace tacit

// libFuzzer target: parse_shaper_profile (netem) over arbitrary text. Every input must either give
// a profile that passes validate_shaper_profile() or throw ShaperProfileError with a reason; any
// other exception, a crash, a leak or UB is a finding. An accepted profile is also queried the
// way the shaper does (phase_index_at / impairments_at at every phase boundary).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <string>

#include "fuzz_check.hpp"
#include "tacit/netem/profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tacit::ShaperProfile p = tacit::parse_shaper_profile(text, "<fuzz>");
    tacit::validate_shaper_profile(p, "<fuzz>");
    FUZZ_CHECK(p.size.limit_bytes >= 1 && p.size.limit_bytes <= tacit::kMaxTeamPayload,
               "size limit out of range");
    FUZZ_CHECK(p.queue_limit >= 1, "queue_limit below 1");
    FUZZ_CHECK(tacit::phase_index_at(p, std::numeric_limits<tacit::TimeNs>::min()) ==
                   (p.phases.empty() || p.phases[0].start_ns > 0 ? -1 : 0),
               "phase before the start");
    for (std::size_t i = 0; i < p.phases.size(); ++i) {
      FUZZ_CHECK(i == 0 || p.phases[i].start_ns > p.phases[i - 1].start_ns,
                 "phase starts not strictly increasing");
      FUZZ_CHECK(tacit::phase_index_at(p, p.phases[i].start_ns) == static_cast<int>(i),
                 "phase_index_at misses a phase start");
      const tacit::ImpairmentParams at = tacit::impairments_at(p, p.phases[i].start_ns);
      if (p.phases[i].loss) FUZZ_CHECK(at.loss.model == p.phases[i].loss->model, "phase loss");
    }
    (void)tacit::impairments_at(p, std::numeric_limits<tacit::TimeNs>::max());
  } catch (const tacit::ShaperProfileError& e) {
    FUZZ_CHECK(e.line() >= 0, "negative error line");
    FUZZ_CHECK(!e.reason().empty(), "error without a reason");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception: %s\n", e.what());
    FUZZ_CHECK(false, "parse_shaper_profile threw something else than ShaperProfileError");
  }
  return 0;
}

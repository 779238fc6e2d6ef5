// libFuzzer target: parse_daemon_config (services/tacitd) over arbitrary text. Every input must
// either give a fully validated DaemonConfig or throw ConfigError with a position and a reason;
// any other exception, a crash, a leak or UB is a finding. The origin is a file inside
// deploy/shaper/ (TACIT_FUZZ_SHAPER_DIR), so `shaper_profile: spl.yaml` and the other profiles
// of the repository resolve and the nested profile loader is exercised too.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_check.hpp"
#include "tacit/daemon/config.hpp"
#include "tacit/netem/profile.hpp"

#ifndef TACIT_FUZZ_SHAPER_DIR
#error "TACIT_FUZZ_SHAPER_DIR must name the deploy/shaper folder"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string origin = std::string(TACIT_FUZZ_SHAPER_DIR) + "/fuzz-robot.yaml";
  try {
    const tacit::DaemonConfig c = tacit::parse_daemon_config(text, origin);
    FUZZ_CHECK(c.team <= 255, "team out of range");
    FUZZ_CHECK(c.team_size >= 1 && c.team_size <= 20, "team_size out of range");
    FUZZ_CHECK(c.robot >= 1 && c.robot <= c.team_size, "robot outside the team");
    FUZZ_CHECK(c.domain <= 232, "domain out of range");
    FUZZ_CHECK(c.tick_rate > 0.0 && c.tick_rate <= 1000.0, "tick_rate out of range");
    FUZZ_CHECK(c.match_duration > 0.0 && c.match_duration <= 1e6, "match_duration out of range");
    FUZZ_CHECK(c.team_budget >= 1 && c.team_budget <= 1000000, "team_budget out of range");
    FUZZ_CHECK(c.roles.empty() || c.roles.size() == 6, "roles is not empty or six roles");
    FUZZ_CHECK(c.shaper_profile != nullptr, "no shaper profile after parsing");
    tacit::validate_shaper_profile(*c.shaper_profile);  // throws if the loader let a bad one by
    tacit::check_agent_config(c);                       // "to_agent_config() does not throw"
    const tacit::TransportConfig t = tacit::to_transport_config(c);
    FUZZ_CHECK(t.backend == c.transport, "transport config names another backend");
    (void)c.effective_seed();
  } catch (const tacit::ConfigError& e) {
    FUZZ_CHECK(e.line() >= 0 && e.column() >= 0, "negative error position");
    FUZZ_CHECK(!e.reason().empty(), "error without a reason");
    FUZZ_CHECK(std::string(e.what()).rfind(origin, 0) == 0, "error does not start with origin");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception: %s\n", e.what());
    FUZZ_CHECK(false, "parse_daemon_config threw something else than ConfigError");
  }
  return 0;
}

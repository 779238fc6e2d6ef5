#pragma once
// What tacitd writes about itself: the statistics file (JSON), the one-line status for systemd,
// and the state file that lets a restarted daemon keep counting its own packets in the match.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "tacit/daemon/config.hpp"
#include "tacit/daemon/daemon_core.hpp"
#include "tacit/daemon/game_controller_input.hpp"
#include "tacit/daemon/run.hpp"
#include "tacit/daemon/shaped_link.hpp"

namespace tacit {

/// The statistics file's content (docs/tacitd.md, "Statistics file") at match time `now`.
nlohmann::json stats_json(const DaemonConfig& config, const DaemonCore& core,
                          const ShapedLink& link, const RunCounters& run, double now,
                          const std::string& shaper_path, const GameControllerInput* gc = nullptr);

/// "role striker, budget left 160, sent 12, heard 40, peers 4" (sd_notify STATUS=).
std::string status_line(const DaemonStatus& s);

/// Seconds of the wall clock since the epoch (the state file's age).
std::int64_t wall_seconds();

/// The packets sent earlier in this match, from the state file at `path`: 0 when there is none,
/// it is unreadable (logged), or older than the match could last.
int read_sent_state(const std::string& path, double match_duration);

/// Writes `j` to `path` atomically (temporary file + rename). Returns false on failure.
bool write_json_file(const std::string& path, const nlohmann::json& j);

}  // namespace tacit

#pragma once
// tacitd's logging: spdlog to stderr. On a terminal: coloured, with a time stamp. Otherwise
// (journald, a pipe, a file): no colours, no time stamp (journald adds one), and a sd-daemon(3)
// priority prefix "<N>" that journald turns into the message's priority.
#include <string>

namespace tacit {

/// Installs the default logger (name "tacitd") at `level` (one of known_log_levels()).
/// `tag` appears in every line (e.g. "robot 3"). Throws std::invalid_argument for an unknown
/// level (nothing changed).
void setup_daemon_logging(const std::string& level, const std::string& tag);

/// Sets the level of the default logger. Throws std::invalid_argument for an unknown level.
void set_daemon_log_level(const std::string& level);

/// sd-daemon priority of an spdlog level name: trace/debug 7, info 6, warn 4, error 3,
/// critical 2, off 6. -1 for an unknown name.
int syslog_priority(const std::string& level);

}  // namespace tacit

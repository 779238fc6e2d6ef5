#include "tacit/daemon/logging.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "tacit/daemon/config.hpp"

namespace tacit {
namespace {

int priority_of(spdlog::level::level_enum l) {
  switch (l) {
    case spdlog::level::trace:
    case spdlog::level::debug:
      return 7;
    case spdlog::level::warn:
      return 4;
    case spdlog::level::err:
      return 3;
    case spdlog::level::critical:
      return 2;
    default:
      return 6;
  }
}

/// %* → the sd-daemon priority digit of the message's level.
class PriorityFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    const char digit = static_cast<char>('0' + priority_of(msg.level));
    dest.push_back(digit);
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<PriorityFlag>();
  }
};

spdlog::level::level_enum parse_level(const std::string& level) {
  const auto& known = known_log_levels();
  if (std::find(known.begin(), known.end(), level) == known.end())
    throw std::invalid_argument("unknown log level '" + level + "'");
  return spdlog::level::from_str(level);
}

}  // namespace

int syslog_priority(const std::string& level) {
  const auto& known = known_log_levels();
  if (std::find(known.begin(), known.end(), level) == known.end()) return -1;
  return priority_of(spdlog::level::from_str(level));
}

void setup_daemon_logging(const std::string& level, const std::string& tag) {
  const auto lvl = parse_level(level);
  std::shared_ptr<spdlog::logger> logger;
  const bool tty = isatty(STDERR_FILENO) == 1;
  if (tty) {
    logger = std::make_shared<spdlog::logger>(
        "tacitd", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
    logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] " + tag + ": %v");
  } else {
    logger = std::make_shared<spdlog::logger>("tacitd",
                                              std::make_shared<spdlog::sinks::stderr_sink_mt>());
    auto formatter = std::make_unique<spdlog::pattern_formatter>();
    formatter->add_flag<PriorityFlag>('*').set_pattern("<%*>" + tag + ": %v");
    logger->set_formatter(std::move(formatter));
  }
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(logger);
}

void set_daemon_log_level(const std::string& level) {
  spdlog::set_level(parse_level(level));
}

}  // namespace tacit

// The Cyclone DDS backend's log sink: counts "deserialization ... failed" lines per watched
// reader and passes every other line to stderr (see cyclonedds_log_sink.hpp).
#include "cyclonedds_log_sink.hpp"

#include <dds/dds.h>
#include <dds/ddsrt/log.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <utility>

namespace tacit::detail {

std::optional<CycloneDeserializeFailure> parse_cyclone_deserialize_failure(
    std::string_view header, std::string_view message) {
  // The format of q_receive.c (Cyclone DDS 0.10):
  //   "data(application, vendor %u.%u): <guid> #<seq>: deserialization %s/%s failed (%s)"
  // searched for, not matched at the start: with tracing on, Cyclone's per-thread buffer may
  // still hold the start of an unfinished trace line.
  constexpr std::string_view kData = "data(application";
  constexpr std::string_view kWhat = ": deserialization ";
  constexpr std::string_view kFailed = " failed (";
  const std::size_t data = message.find(kData);
  if (data == std::string_view::npos) return std::nullopt;
  const std::size_t what = message.find(kWhat, data);
  if (what == std::string_view::npos) return std::nullopt;
  const std::size_t names_begin = what + kWhat.size();
  const std::size_t failed = message.find(kFailed, names_begin);
  if (failed == std::string_view::npos) return std::nullopt;
  const std::string_view names = message.substr(names_begin, failed - names_begin);
  const std::size_t slash = names.rfind('/');
  if (slash == std::string_view::npos || slash + 1 == names.size()) return std::nullopt;

  CycloneDeserializeFailure f;
  f.topic = std::string(names.substr(0, slash));
  f.type_name = std::string(names.substr(slash + 1));
  // Header "%10u.%06d [%u] %*.*s: " (a global line has "[]"). Cyclone 0.10.2 leaves
  // dds_log_data_t::domid unset (fixed in 11.0), so the domain comes from here.
  const std::size_t open = header.find('[');
  const std::size_t close = open == std::string_view::npos ? open : header.find(']', open);
  if (close != std::string_view::npos && close > open + 1 && close - open <= 11) {
    std::uint64_t id = 0;
    bool digits = true;
    for (const char c : header.substr(open + 1, close - open - 1)) {
      if (c < '0' || c > '9') {
        digits = false;
        break;
      }
      id = id * 10 + static_cast<std::uint64_t>(c - '0');
    }
    if (digits && id <= UINT32_MAX) f.domain_id = static_cast<std::uint32_t>(id);
  }
  return f;
}

namespace {

struct Watch {
  std::uint32_t domain_id;
  std::string topic;
  std::string type_name;
  std::atomic<std::uint64_t>* counter;
};

/// The watches of every Cyclone channel of the process. Process-wide because Cyclone's log sink
/// is; allocated once and never destroyed, so that a Cyclone thread that logs while the process
/// exits never meets a destroyed mutex.
class SinkRegistry {
 public:
  static SinkRegistry& instance() {
    static SinkRegistry* const registry = new SinkRegistry;
    return *registry;
  }

  std::uint64_t add(Watch w) {
    std::lock_guard install(install_mutex_);
    std::uint64_t id = 0;
    {
      std::lock_guard lock(mutex_);
      id = ++next_id_;
      watches_.emplace(id, std::move(w));
    }
    if (!installed_) {
      dds_set_log_sink(&SinkRegistry::sink, this);
      installed_ = true;
    }
    return id;
  }

  void remove(std::uint64_t id) {
    std::lock_guard install(install_mutex_);
    bool empty = false;
    {
      std::lock_guard lock(mutex_);
      watches_.erase(id);
      empty = watches_.empty();
    }
    if (empty && installed_) {
      dds_set_log_sink(nullptr, nullptr);  // Cyclone's default sink again
      installed_ = false;
    }
  }

 private:
  SinkRegistry() = default;

  /// Runs on whichever Cyclone thread logs, under Cyclone's log lock (a read lock: several at
  /// once). dds_set_log_sink takes that lock for writing and waits for running sinks, so add()
  /// and remove() call it without holding mutex_, the only lock taken here.
  static void sink(void* arg, const dds_log_data_t* data) {
    auto* self = static_cast<SinkRegistry*>(arg);
    // Cyclone's own sink prints the header that precedes the message in its buffer; so do we.
    const std::size_t hdrsize = data->hdrsize <= 256 ? data->hdrsize : 0;
    const char* const line = data->message - hdrsize;
    if ((data->priority & DDS_LC_WARNING) != 0) {
      const auto failure = parse_cyclone_deserialize_failure(
          std::string_view(line, hdrsize), std::string_view(data->message, data->size));
      if (failure && self->count(*failure)) return;
    }
    // As Cyclone's default sink: header, message and its newline, to stderr.
    std::fwrite(line, 1, hdrsize + data->size + 1, stderr);
    std::fflush(stderr);
  }

  /// Counts `f` in every matching watch; true if there was one. A line without a domain or a
  /// topic (Cyclone did not know them) counts in every watch of that type in any domain / topic.
  bool count(const CycloneDeserializeFailure& f) {
    std::lock_guard lock(mutex_);
    bool counted = false;
    for (auto& [id, w] : watches_) {
      if (w.type_name != f.type_name) continue;
      if (f.domain_id && *f.domain_id != w.domain_id) continue;
      if (!f.topic.empty() && f.topic != w.topic) continue;
      w.counter->fetch_add(1, std::memory_order_relaxed);
      counted = true;
    }
    return counted;
  }

  std::mutex install_mutex_;  // serialises add()/remove() and installed_; never taken by sink()
  std::mutex mutex_;          // watches_, next_id_
  std::map<std::uint64_t, Watch> watches_;
  std::uint64_t next_id_ = 0;
  bool installed_ = false;
};

}  // namespace

CycloneDeserializeWatch::CycloneDeserializeWatch(std::uint32_t domain_id, std::string topic,
                                                 std::string type_name,
                                                 std::atomic<std::uint64_t>& counter)
    : id_(SinkRegistry::instance().add(
          Watch{domain_id, std::move(topic), std::move(type_name), &counter})) {}

CycloneDeserializeWatch::~CycloneDeserializeWatch() {
  SinkRegistry::instance().remove(id_);
}

}  // namespace tacit::detail

#pragma once
// Private to the Cyclone DDS backend: counting the samples Cyclone cannot deserialize for one of
// our readers, and keeping Cyclone's line for each of them off stderr.
//
// Cyclone DDS 0.10 drops a received sample that does not deserialize as the reader's type
// (malformed CDR, or a sequence or string over its IDL bound: a writer of a wider type with the
// same name) in remote_make_sample() (q_receive.c) and reports it only as a warning on its log,
// one line per sample:
//   data(application, vendor 1.16): <writer guid> #<seq>: deserialization <topic>/<type> failed
//   (for reasons unknown)
// No reader status changes (tried: dds_get_sample_lost_status and dds_get_sample_rejected_status
// both stay 0 for it), so the log is the only place to see it. A CycloneDeserializeWatch
// registers one reader's domain, topic, type and counter; while at least one exists in the
// process, the backend's log sink is installed (dds_set_log_sink is process-wide). The sink
// counts each such line in every watch of that domain, topic and type, and drops the line when
// at least one watch counted it; every other log line goes to stderr unchanged, as Cyclone's
// default sink writes it. Removing the last watch restores Cyclone's default sink.
//
// The registry behind the sink is the one process-wide mutable state of the backend; it lives in
// cyclonedds_log_sink.cpp and is reachable only through CycloneDeserializeWatch.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace tacit::detail {

/// Counts failed deserializations of one reader. Not copyable; thread-safe.
class CycloneDeserializeWatch {
 public:
  /// Counts in `counter` (which must outlive the watch) every sample of type `type_name` on
  /// `topic` in Cyclone domain `domain_id` that Cyclone failed to deserialize, from now until
  /// the watch is destroyed. Installs the backend's log sink if this is the first watch.
  CycloneDeserializeWatch(std::uint32_t domain_id, std::string topic, std::string type_name,
                          std::atomic<std::uint64_t>& counter);
  /// Restores Cyclone's default log sink if this was the last watch. Once it returns, `counter`
  /// is no longer touched.
  ~CycloneDeserializeWatch();
  CycloneDeserializeWatch(const CycloneDeserializeWatch&) = delete;
  CycloneDeserializeWatch& operator=(const CycloneDeserializeWatch&) = delete;

 private:
  std::uint64_t id_;
};

/// What one of Cyclone's "deserialization ... failed" lines names.
struct CycloneDeserializeFailure {
  std::optional<std::uint32_t> domain_id;  ///< from the line's header "[<domain>]", if present
  std::string topic;                       ///< empty when Cyclone did not know the writer's topic
  std::string type_name;
};

/// Parses Cyclone's log line (`header`: the "<time> [<domain>] <thread>: " prefix Cyclone's own
/// sink prints; `message`: the text after it) if it reports a received sample that failed to
/// deserialize; nullopt for any other line. Topic names may contain '/', type names do not.
std::optional<CycloneDeserializeFailure> parse_cyclone_deserialize_failure(
    std::string_view header, std::string_view message);

}  // namespace tacit::detail

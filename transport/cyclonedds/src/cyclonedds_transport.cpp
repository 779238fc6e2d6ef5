// Cyclone DDS backend (C API, dds/dds.h): team channels. With local_cyclonedds.cpp, the only
// translation units with Cyclone headers.
//
// One transport = one Cyclone domain (created in code with dds_create_domain and the XML of
// cyclonedds_config_xml(), or the user's vendor_xml) + one participant. A channel = a topic, a
// writer and a reader with a data-available listener that drains the reader into the bounded
// ReceiveQueue; the channel's own writes, which Cyclone delivers to its reader too, are told by
// publication handle (not by team+sender). Entities shared by the transport and its channels
// live in a shared_ptr, so the transport may be destroyed before its channels. Local channels:
// local_cyclonedds.cpp. Samples Cyclone cannot deserialize for the reader are counted from its log
// (cyclonedds_log_sink.hpp).
#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "backends.hpp"
#include "cyclonedds_domain.hpp"
#include "cyclonedds_log_sink.hpp"
#include "local_base.hpp"
#include "tacit/transport/cyclonedds_config.hpp"
#include "tacit_team.h"

namespace tacit::detail {
namespace {

constexpr const char* kBackend = "cyclonedds";

std::string rc_text(dds_return_t rc) {
  return cyclone_rc_text(rc);
}

using Qos = CycloneQos;

class CycloneChannel final : public Channel {
 public:
  CycloneChannel(std::shared_ptr<CycloneDomain> domain, const Clock& clock, ChannelConfig config)
      : domain_(std::move(domain)),
        clock_(clock),
        config_(std::move(config)),
        queue_(clock, config_.qos.inbox_capacity) {
    const std::string who = std::string(kBackend) + " channel '" + config_.topic + "': ";
    topic_ = dds_create_topic(domain_->participant, &tacit_wire_TeamPacket_desc,
                              config_.topic.c_str(), nullptr, nullptr);
    if (topic_ < 0) throw TransportError(who + "dds_create_topic failed: " + rc_text(topic_));

    Qos qos;
    set_cyclone_channel_qos(qos.q, config_.qos);

    writer_ = dds_create_writer(domain_->participant, topic_, qos.q, nullptr);
    if (writer_ < 0) {
      const dds_entity_t rc = writer_;
      dds_delete(topic_);
      throw TransportError(who + "dds_create_writer failed: " + rc_text(rc));
    }
    // Before the reader exists: drain() tells our own echoes by this handle (and reads it
    // unlocked, so it never changes once the reader can call back).
    const dds_return_t handle_rc = dds_get_instance_handle(writer_, &own_writer_handle_);
    if (handle_rc != DDS_RETCODE_OK || own_writer_handle_ == 0) {
      dds_delete(writer_);
      dds_delete(topic_);
      throw TransportError(who + "dds_get_instance_handle(writer) failed: " + rc_text(handle_rc));
    }
    // Before the reader exists, so that no failed sample of it is missed (or printed).
    watch_.emplace(domain_->domain_id, config_.topic, tacit_wire_TeamPacket_desc.m_typename,
                   deserialize_failed_);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &CycloneChannel::on_data_available);
    reader_ = dds_create_reader(domain_->participant, topic_, qos.q, listener);
    dds_delete_listener(listener);
    if (reader_ < 0) {
      const dds_entity_t rc = reader_;
      dds_delete(writer_);
      dds_delete(topic_);
      throw TransportError(who + "dds_create_reader failed: " + rc_text(rc));
    }
    dds_get_instance_handle(reader_, &own_reader_handle_);
  }

  ~CycloneChannel() override { close(); }

  TransportStatus publish(std::span<const std::uint8_t> payload) override {
    const TransportStatus status = publish_packet(
        make_team_packet(config_.team, config_.sender, next_sequence_, clock_.now_ns(), payload));
    if (status == TransportStatus::ok) ++next_sequence_;
    return status;
  }

  TransportStatus publish_packet(const TeamPacket& packet) override {
    std::lock_guard lock(mutex_);
    TransportStatus status = TransportStatus::ok;
    if (closed_) {
      status = TransportStatus::closed;
    } else if (packet.payload.size() > kMaxTeamPayload) {
      status = TransportStatus::payload_too_large;
    } else {
      tacit_wire_TeamPacket sample{};
      sample.team = packet.team;
      sample.sender = packet.sender;
      sample.sequence = packet.sequence;
      sample.send_stamp_ns = packet.send_stamp_ns;
      sample.flags = packet.flags;
      // The sample only borrows the payload: dds_write serializes before it returns.
      sample.payload._maximum = static_cast<uint32_t>(packet.payload.size());
      sample.payload._length = static_cast<uint32_t>(packet.payload.size());
      sample.payload._buffer = const_cast<uint8_t*>(packet.payload.data());
      sample.payload._release = false;
      const dds_return_t rc = dds_write(writer_, &sample);
      if (rc != DDS_RETCODE_OK) status = TransportStatus::backend_error;
    }
    if (status == TransportStatus::ok) {
      ++counters_.published;
      counters_.bytes_published += packet.payload.size();
    } else {
      ++counters_.publish_failed;
    }
    return status;
  }

  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max) override {
    return queue_.take(out, max);
  }

  bool wait(std::chrono::nanoseconds timeout) override { return queue_.wait(timeout); }

  /// Remote peers on the topic: the smaller of (readers matched by our writer) and (writers
  /// matched by our reader), our own reader/writer excluded. A peer counts once it can both
  /// hear us and be heard. 0 after close().
  int matched_peers() const override {
    std::lock_guard lock(mutex_);
    if (closed_) return 0;
    const int readers = count_matched(writer_, own_reader_handle_, &dds_get_matched_subscriptions);
    const int writers = count_matched(reader_, own_writer_handle_, &dds_get_matched_publications);
    if (readers < 0 || writers < 0) return -1;
    return std::min(readers, writers);
  }

  void close() override {
    {
      std::lock_guard lock(mutex_);
      if (closed_) return;
      closed_ = true;
    }
    queue_.close();
    // dds_delete waits for a running listener callback of the reader to finish. Not under our
    // mutex: the callback does not take it, but keep lock order trivial anyway.
    dds_delete(reader_);
    dds_delete(writer_);
    dds_delete(topic_);
    watch_.reset();  // after the reader: its failed samples stay off stderr to the end
  }

  ChannelCounters counters() const override {
    ChannelCounters c;
    {
      std::lock_guard lock(mutex_);
      c = counters_;
    }
    queue_.fill_counters(c);
    c.deserialize_failed = deserialize_failed_.load(std::memory_order_relaxed);
    return c;
  }

  std::string backend_name() const override { return kBackend; }

 private:
  using MatchedFn = dds_return_t (*)(dds_entity_t, dds_instance_handle_t*, size_t);

  static int count_matched(dds_entity_t entity, dds_instance_handle_t own, MatchedFn fn) {
    std::vector<dds_instance_handle_t> handles(64);
    dds_return_t n = fn(entity, handles.data(), handles.size());
    if (n > static_cast<dds_return_t>(handles.size())) {
      handles.resize(static_cast<std::size_t>(n) + 16);
      n = fn(entity, handles.data(), handles.size());
    }
    if (n < 0) return -1;
    const auto end = handles.begin() + std::min<std::ptrdiff_t>(n, std::ssize(handles));
    return static_cast<int>(
        std::count_if(handles.begin(), end, [own](dds_instance_handle_t h) { return h != own; }));
  }

  static void on_data_available(dds_entity_t reader, void* arg) {
    static_cast<CycloneChannel*>(arg)->drain(reader);
  }

  /// Runs on a Cyclone receive thread (or the writer's, for local delivery): takes everything
  /// the reader has (loaned samples). A sample of our own writer is an echo, whatever ids it
  /// carries; any other writer's sample is delivered, even one claiming our team+sender.
  void drain(dds_entity_t reader) {
    constexpr std::size_t kBatch = 32;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    for (;;) {
      const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* s = static_cast<const tacit_wire_TeamPacket*>(samples[i]);
        TeamPacket packet;
        packet.team = s->team;
        packet.sender = s->sender;
        packet.sequence = s->sequence;
        packet.send_stamp_ns = s->send_stamp_ns;
        packet.flags = s->flags;
        packet.payload.assign(s->payload._buffer, s->payload._buffer + s->payload._length);
        queue_.push(std::move(packet), infos[i].publication_handle == own_writer_handle_);
      }
      dds_return_loan(reader, samples, n);
      if (n < static_cast<dds_return_t>(kBatch)) break;
    }
  }

  std::shared_ptr<CycloneDomain> domain_;
  const Clock& clock_;
  const ChannelConfig config_;
  ReceiveQueue queue_;
  dds_entity_t topic_ = 0;
  dds_entity_t writer_ = 0;
  dds_entity_t reader_ = 0;
  dds_instance_handle_t own_writer_handle_ = 0;  // set before the reader exists, then constant
  dds_instance_handle_t own_reader_handle_ = 0;
  mutable std::mutex mutex_;  // closed_, counters_, writer use
  bool closed_ = false;
  std::uint32_t next_sequence_ = 0;
  ChannelCounters counters_;
  std::atomic<std::uint64_t> deserialize_failed_{0};  // counted by watch_, on Cyclone's threads
  std::optional<CycloneDeserializeWatch> watch_;      // from before the reader to after it
};

class CycloneTransport final : public Transport {
 public:
  CycloneTransport(std::shared_ptr<CycloneDomain> domain, const Clock& clock)
      : domain_(std::move(domain)), clock_(clock) {}

  std::unique_ptr<Channel> open_channel(const ChannelConfig& config) override {
    validate_channel_config(config, kBackend);
    return std::make_unique<CycloneChannel>(domain_, clock_, config);
  }

  std::unique_ptr<LocalChannel> open_local(const LocalChannelConfig& config) override {
    validate_local_config(config, kBackend);
    return make_cyclonedds_local_channel(domain_, config);
  }

  std::string backend_name() const override { return kBackend; }

 private:
  std::shared_ptr<CycloneDomain> domain_;
  const Clock& clock_;
};

}  // namespace

std::unique_ptr<Transport> make_cyclonedds_transport(const TransportConfig& config,
                                                     const TransportContext& context) {
  if (context.clock == nullptr) throw TransportError("cyclonedds transport: no clock given");
  validate_dds_config(config, kBackend);
  const std::string xml = config.vendor_xml.empty() ? cyclonedds_config_xml(config)
                                                    : read_vendor_file(config.vendor_xml, kBackend);
  const auto domain_id = static_cast<dds_domainid_t>(config.domain_id);

  auto domain = std::make_shared<CycloneDomain>();
  domain->domain_id = config.domain_id;
  domain->domain = dds_create_domain(domain_id, xml.c_str());
  if (domain->domain < 0) {
    const dds_entity_t rc = domain->domain;
    domain->domain = 0;
    if (rc == DDS_RETCODE_PRECONDITION_NOT_MET)
      throw TransportError("cyclonedds transport: domain " + std::to_string(config.domain_id) +
                           " already exists in this process (one cyclonedds transport per "
                           "domain per process; open more channels on it instead)");
    throw TransportError("cyclonedds transport: dds_create_domain(" +
                         std::to_string(config.domain_id) + ") refused the configuration" +
                         (config.vendor_xml.empty() ? "" : " in '" + config.vendor_xml + "'") +
                         ": " + rc_text(rc) + " (Cyclone logs the reason on stderr)");
  }
  domain->participant = dds_create_participant(domain_id, nullptr, nullptr);
  if (domain->participant < 0) {
    const dds_entity_t rc = domain->participant;
    domain->participant = 0;
    throw TransportError("cyclonedds transport: dds_create_participant(" +
                         std::to_string(config.domain_id) + ") failed: " + rc_text(rc));
  }
  return std::make_unique<CycloneTransport>(std::move(domain), *context.clock);
}

}  // namespace tacit::detail

// Fast DDS 2.9 backend (DCPS API, fastdds/dds/...). With local_fastdds.cpp, the only translation
// units with Fast DDS headers (each such TU costs 4-7 s to compile).
//
// One transport = one DomainParticipant whose QoS is built in code from the TransportConfig
// (UDPv4 whitelisted to interface_address, built-in transports off, maxInitialPeersRange raised)
// or read from the participant profile "tacit_participant" of the user's vendor_xml. A channel =
// a writer and a reader (data sharing off unless shared_memory) on a topic shared per name; the
// reader's listener drains into the bounded ReceiveQueue, telling the channel's own writes (which
// Fast DDS delivers to its reader too) by publication handle, not by team+sender. Local channels:
// local_fastdds.cpp. The participant (fastdds_participant.hpp) lives in a shared_ptr held by the
// transport and its channels. Samples that do not deserialize: CheckedType and DeserializeScope
// there.
#include <fastdds/rtps/common/PortParameters.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "backends.hpp"
#include "fastdds_participant.hpp"
#include "local_base.hpp"
#include "tacit_teamPubSubTypes.h"

namespace tacit::detail {

namespace dds = eprosima::fastdds::dds;

namespace {

/// The counter of the innermost DeserializeScope of this thread (fastdds_participant.hpp).
thread_local std::atomic<std::uint64_t>* t_deserialize_failed = nullptr;

/// The IDL bound the generated deserializer does not check.
bool within_bounds(const tacit::wire::TeamPacket& s) {
  return s.payload().size() <= kMaxTeamPayload;
}

using CheckedTeamPacketType =
    CheckedType<tacit::wire::TeamPacketPubSubType, tacit::wire::TeamPacket, &within_bounds>;

}  // namespace

DeserializeScope::DeserializeScope(std::atomic<std::uint64_t>& counter)
    : previous_(t_deserialize_failed) {
  t_deserialize_failed = &counter;
}

DeserializeScope::~DeserializeScope() {
  t_deserialize_failed = previous_;
}

void count_deserialize_failure() {
  if (t_deserialize_failed != nullptr)
    t_deserialize_failed->fetch_add(1, std::memory_order_relaxed);
}

FastParticipant::FastParticipant(dds::DomainParticipant* participant) : participant_(participant) {
  using eprosima::fastrtps::types::ReturnCode_t;
  dds::TypeSupport type(new CheckedTeamPacketType());
  type_name_ = type.get_type_name();
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    destroy();
    throw TransportError("fastdds transport: register_type failed");
  }
  publisher_ = participant_->create_publisher(dds::PublisherQos());
  subscriber_ = participant_->create_subscriber(dds::SubscriberQos());
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    destroy();
    throw TransportError("fastdds transport: create_publisher/create_subscriber failed");
  }
}

dds::Topic* FastParticipant::topic(const std::string& name) {
  std::lock_guard lock(mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  dds::Topic* t = participant_->create_topic(name, type_name_, dds::TopicQos());
  if (t == nullptr) throw TransportError("fastdds channel '" + name + "': create_topic failed");
  topics_.emplace(name, t);
  return t;
}

dds::Topic* FastParticipant::topic(const std::string& name, dds::TypeSupport type) {
  using eprosima::fastrtps::types::ReturnCode_t;
  std::lock_guard lock(mutex_);
  const std::string type_name = type.get_type_name();
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type_name)
      throw TransportError("fastdds channel '" + name + "': topic exists with type " +
                           it->second->get_type_name() + ", not " + type_name);
    return it->second;
  }
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw TransportError("fastdds channel '" + name + "': register_type " + type_name + " failed");
  dds::Topic* t = participant_->create_topic(name, type_name, dds::TopicQos());
  if (t == nullptr) throw TransportError("fastdds channel '" + name + "': create_topic failed");
  topics_.emplace(name, t);
  return t;
}

void FastParticipant::destroy() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

namespace {

namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kBackend = "fastdds";
/// The participant profile read from TransportConfig::vendor_xml.
constexpr const char* kProfileName = "tacit_participant";
/// SPDP multicast group of the RTPS specification (both vendors' default).
constexpr const char* kSpdpMulticastGroup = "239.255.0.1";

std::string rc_text(const ReturnCode_t& rc) {
  return "ReturnCode " + std::to_string(rc());
}

rtps::Locator_t udpv4_locator(const std::string& address, std::uint32_t port) {
  rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(loc, address);
  loc.port = port;
  return loc;
}

/// The participant QoS of the in-code defaults (see docs/dds-interop.md and
/// deploy/dds/fastdds.xml, which is the same for the defaults).
dds::DomainParticipantQos participant_qos_from_config(const TransportConfig& config) {
  dds::DomainParticipantQos qos;  // library defaults, not the factory's (XML-influenced) default
  qos.name("tacit");
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back(config.interface_address);
  // Unicast initial peers without a port are expanded to the ports of participant ids
  // 0..maxInitialPeersRange-1 (default 4: a team of 7 would not find each other).
  udp->maxInitialPeersRange = kDdsParticipantsPerHost;
  transport.user_transports.push_back(udp);
  if (config.shared_memory) {
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }

  auto& builtin = qos.wire_protocol().builtin;
  const rtps::PortParameters ports;
  if (config.allow_multicast) {
    builtin.initialPeersList.push_back(
        udpv4_locator(kSpdpMulticastGroup, ports.getMulticastPort(config.domain_id)));
  } else {
    // A unicast metatraffic locator and no multicast one: Fast DDS then sends no multicast at all
    // and listens for discovery on the well-known unicast port of its participant id.
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(udpv4_locator(config.interface_address, 0));
    builtin.initialPeersList.push_back(udpv4_locator(config.interface_address, 0));
  }
  for (const auto& peer : config.peers) builtin.initialPeersList.push_back(udpv4_locator(peer, 0));
  return qos;
}

class FastChannel;

/// Matched endpoints seen by the listeners (Fast DDS 2.9 does not implement
/// get_matched_subscriptions / get_matched_publications).
class MatchTracker {
 public:
  void update(const rtps::InstanceHandle_t& handle, int change) {
    std::lock_guard lock(mutex_);
    if (change > 0) handles_.insert(handle);
    if (change < 0) handles_.erase(handle);
  }
  int count_excluding(const rtps::InstanceHandle_t& own) const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(handles_.size() - handles_.count(own));
  }

 private:
  mutable std::mutex mutex_;
  std::set<rtps::InstanceHandle_t> handles_;
};

class ReaderListener final : public dds::DataReaderListener {
 public:
  ReaderListener(ReceiveQueue& queue, MatchTracker& writers,
                 std::atomic<std::uint64_t>& deserialize_failed)
      : queue_(queue), writers_(writers), deserialize_failed_(deserialize_failed) {}
  /// The channel's own writer: its samples are echoes, whatever ids they carry; any other
  /// writer's sample is delivered, even one claiming our team+sender. Set before the reader
  /// exists, constant after.
  rtps::InstanceHandle_t own_writer;

  void on_data_available(dds::DataReader* reader) override {
    // Samples that do not deserialize are dropped inside take_next_sample, counted here.
    const DeserializeScope scope(deserialize_failed_);
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      TeamPacket packet;
      packet.team = sample_.team();
      packet.sender = sample_.sender();
      packet.sequence = sample_.sequence();
      packet.send_stamp_ns = sample_.send_stamp_ns();
      packet.flags = sample_.flags();
      packet.payload = sample_.payload();
      queue_.push(std::move(packet), info.publication_handle == own_writer);
    }
  }

  void on_subscription_matched(dds::DataReader*,
                               const dds::SubscriptionMatchedStatus& status) override {
    writers_.update(status.last_publication_handle, status.current_count_change);
  }

 private:
  ReceiveQueue& queue_;
  MatchTracker& writers_;
  std::atomic<std::uint64_t>& deserialize_failed_;
  tacit::wire::TeamPacket sample_;  // only touched by the listener thread
};

class WriterListener final : public dds::DataWriterListener {
 public:
  explicit WriterListener(MatchTracker& readers) : readers_(readers) {}
  void on_publication_matched(dds::DataWriter*,
                              const dds::PublicationMatchedStatus& status) override {
    readers_.update(status.last_subscription_handle, status.current_count_change);
  }

 private:
  MatchTracker& readers_;
};

class FastChannel final : public Channel {
 public:
  FastChannel(std::shared_ptr<FastParticipant> participant, const Clock& clock,
              ChannelConfig config, bool shared_memory)
      : participant_(std::move(participant)),
        clock_(clock),
        config_(std::move(config)),
        queue_(clock, config_.qos.inbox_capacity),
        reader_listener_(queue_, matched_writers_, deserialize_failed_),
        writer_listener_(matched_readers_) {
    const std::string who = std::string(kBackend) + " channel '" + config_.topic + "': ";
    dds::Topic* topic = participant_->topic(config_.topic);

    dds::DataWriterQos wqos;
    apply_channel_qos(wqos, config_.qos, shared_memory);
    wqos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
    writer_ = participant_->publisher()->create_datawriter(topic, wqos, &writer_listener_);
    if (writer_ == nullptr) throw TransportError(who + "create_datawriter failed");
    own_writer_handle_ = writer_->get_instance_handle();
    if (!own_writer_handle_.isDefined()) {
      participant_->publisher()->delete_datawriter(writer_);
      throw TransportError(who + "the writer has no instance handle");
    }
    reader_listener_.own_writer = own_writer_handle_;  // before the reader can call back

    dds::DataReaderQos rqos;
    apply_channel_qos(rqos, config_.qos, shared_memory);
    accept_any_sample_size(rqos);
    reader_ = participant_->subscriber()->create_datareader(topic, rqos, &reader_listener_);
    if (reader_ == nullptr) {
      participant_->publisher()->delete_datawriter(writer_);
      throw TransportError(who + "create_datareader failed");
    }
    own_reader_handle_ = reader_->get_instance_handle();
  }

  ~FastChannel() override { close(); }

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
      sample_.team(packet.team);
      sample_.sender(packet.sender);
      sample_.sequence(packet.sequence);
      sample_.send_stamp_ns(packet.send_stamp_ns);
      sample_.flags(packet.flags);
      sample_.payload().assign(packet.payload.begin(), packet.payload.end());
      if (!writer_->write(&sample_)) status = TransportStatus::backend_error;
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
  /// matched by our reader), our own reader/writer excluded. 0 after close().
  int matched_peers() const override {
    std::lock_guard lock(mutex_);
    if (closed_) return 0;
    return std::min(matched_readers_.count_excluding(own_reader_handle_),
                    matched_writers_.count_excluding(own_writer_handle_));
  }

  void close() override {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    closed_ = true;
    queue_.close();
    // The listeners are members: deleting the endpoints first guarantees no callback runs after.
    participant_->subscriber()->delete_datareader(reader_);
    participant_->publisher()->delete_datawriter(writer_);
    reader_ = nullptr;
    writer_ = nullptr;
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
  std::shared_ptr<FastParticipant> participant_;
  const Clock& clock_;
  const ChannelConfig config_;
  ReceiveQueue queue_;
  std::atomic<std::uint64_t> deserialize_failed_{0};  // before reader_listener_, which uses it
  MatchTracker matched_readers_;
  MatchTracker matched_writers_;
  ReaderListener reader_listener_;
  WriterListener writer_listener_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  rtps::InstanceHandle_t own_writer_handle_;
  rtps::InstanceHandle_t own_reader_handle_;
  mutable std::mutex mutex_;  // closed_, counters_, sample_, endpoint lifetime
  bool closed_ = false;
  std::uint32_t next_sequence_ = 0;
  tacit::wire::TeamPacket sample_;
  ChannelCounters counters_;
};

class FastTransport final : public Transport {
 public:
  FastTransport(std::shared_ptr<FastParticipant> participant, const Clock& clock,
                bool shared_memory)
      : participant_(std::move(participant)), clock_(clock), shared_memory_(shared_memory) {}

  std::unique_ptr<Channel> open_channel(const ChannelConfig& config) override {
    validate_channel_config(config, kBackend);
    return std::make_unique<FastChannel>(participant_, clock_, config, shared_memory_);
  }

  std::unique_ptr<LocalChannel> open_local(const LocalChannelConfig& config) override {
    validate_local_config(config, kBackend);
    return make_fastdds_local_channel(participant_, config, shared_memory_);
  }

  std::string backend_name() const override { return kBackend; }

 private:
  std::shared_ptr<FastParticipant> participant_;
  const Clock& clock_;
  bool shared_memory_;
};

}  // namespace

std::unique_ptr<Transport> make_fastdds_transport(const TransportConfig& config,
                                                  const TransportContext& context) {
  if (context.clock == nullptr) throw TransportError("fastdds transport: no clock given");
  validate_dds_config(config, kBackend);
  auto* factory = dds::DomainParticipantFactory::get_instance();

  dds::DomainParticipantQos qos;
  if (config.vendor_xml.empty()) {
    qos = participant_qos_from_config(config);
  } else {
    // Fast DDS would fall back to its defaults (every interface) with only a log line if the
    // file were missing or invalid, so every step is checked here.
    const std::string text = read_vendor_file(config.vendor_xml, kBackend);
    // Loaded profiles are process-wide in Fast DDS: check that this file itself defines the
    // profile, so that a profile of an earlier file is never used silently.
    const std::regex profile_re(R"(<participant[^>]*profile_name\s*=\s*["']tacit_participant["'])");
    if (!std::regex_search(text, profile_re))
      throw TransportError("fastdds transport: vendor_xml '" + config.vendor_xml +
                           "' has no participant profile named '" + kProfileName + "'");
    // Loaded profiles and transport ids are process-wide in Fast DDS, and loading a second file
    // that defines them again only logs an error and keeps the first. Reset the profile store so
    // that the profile used is the one of this file. (Participants keep copies of their QoS.)
    eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
    const ReturnCode_t rc = factory->load_XML_profiles_file(config.vendor_xml);
    if (rc != ReturnCode_t::RETCODE_OK)
      throw TransportError("fastdds transport: vendor_xml '" + config.vendor_xml +
                           "' is not a valid Fast DDS XML profile file (" + rc_text(rc) + ")");
    if (factory->get_participant_qos_from_profile(kProfileName, qos) != ReturnCode_t::RETCODE_OK)
      throw TransportError("fastdds transport: vendor_xml '" + config.vendor_xml +
                           "' has no participant profile named '" + kProfileName + "'");
  }

  dds::DomainParticipant* participant =
      factory->create_participant(static_cast<dds::DomainId_t>(config.domain_id), qos);
  if (participant == nullptr)
    throw TransportError("fastdds transport: create_participant(" +
                         std::to_string(config.domain_id) +
                         ") failed (Fast DDS logs the reason on stderr)");
  auto shared = std::make_shared<FastParticipant>(participant);
  return std::make_unique<FastTransport>(std::move(shared), *context.clock, config.shared_memory);
}

}  // namespace tacit::detail

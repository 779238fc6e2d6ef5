// The wide tacit::wire::TeamPacket writer of tacit-hostile-fastdds (see hostile_fastdds.hpp).
// fastddsgen's code for tests/hostile/tacit_team_wide.idl declares the same C++ class names as
// that of idl/tacit_team.idl; this file and that code are compiled with the IDL module renamed
// (-Dtacit=hostile_wide, CMakeLists.txt), so both types can live in one program. The registered
// type name is a string in the generated code, "tacit::wire::TeamPacket", unchanged.
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include <atomic>
#include <string>

#include "hostile_fastdds.hpp"
#include "tacit_team_widePubSubTypes.h"

namespace hostile_fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;

class Matched final : public dds::DataWriterListener {
 public:
  void on_publication_matched(dds::DataWriter*,
                              const dds::PublicationMatchedStatus& status) override {
    count = status.current_count;
  }
  std::atomic<int> count{0};
};

class FastWideWriter final : public WideWriter {
 public:
  explicit FastWideWriter(std::uint32_t domain) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    participant_ =
        factory->create_participant(static_cast<dds::DomainId_t>(domain), participant_qos(domain));
    if (participant_ == nullptr) return;
    dds::TypeSupport type(new tacit::wire::TeamPacketPubSubType());
    if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      return;
    topic_ = participant_->create_topic("tacit_team", type.get_type_name(), dds::TopicQos());
    publisher_ = participant_->create_publisher(dds::PublisherQos());
    if (topic_ == nullptr || publisher_ == nullptr) return;
    dds::DataWriterQos qos;
    endpoint_qos(qos, false, 16);
    // Fast DDS shares one payload pool per topic name in a process, sized by its first writer's
    // type (here the narrow team writer's: the wide samples would not fit and write() fails).
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
    writer_ = publisher_->create_datawriter(topic_, qos, &matched_);
  }
  ~FastWideWriter() override {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  FastWideWriter(const FastWideWriter&) = delete;
  FastWideWriter& operator=(const FastWideWriter&) = delete;

  bool ok() const { return writer_ != nullptr; }
  int matched() const override { return writer_ != nullptr ? matched_.count.load() : -1; }
  int write(std::uint16_t team, std::uint16_t sender, std::uint32_t sequence,
            std::int64_t send_stamp_ns, std::uint8_t flags, const std::uint8_t* payload,
            std::uint32_t length) override {
    if (writer_ == nullptr || length > 255) return -1;
    sample_.team(team);
    sample_.sender(sender);
    sample_.sequence(sequence);
    sample_.send_stamp_ns(send_stamp_ns);
    sample_.flags(flags);
    sample_.payload().assign(payload, payload + length);
    return writer_->write(&sample_) ? 0 : -1;
  }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::Topic* topic_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  Matched matched_;
  tacit::wire::TeamPacket sample_;
};

}  // namespace

std::unique_ptr<WideWriter> open_wide_writer(std::uint32_t domain) {
  auto w = std::make_unique<FastWideWriter>(domain);
  if (!w->ok()) return nullptr;
  return w;
}

}  // namespace hostile_fastdds

// tacit-wide-publisher-fastdds: a plain Fast DDS writer of the wider types of
// tests/transport/wide/tacit_wide.idl (same type names as tacit's, larger bounds), no tacit
// library. Used by test_dds_deserialize; the Fast DDS twin of wide_publisher_cyclonedds.c (same
// arguments, protocol and samples: see there).
// Usage: tacit-wide-publisher-fastdds <domain> <team|perception> <bad> <good> <profile file>
//   <profile file>: a Fast DDS XML file with the participant profile "tacit_participant"
//   (deploy/dds/fastdds.xml: the fastdds backend's defaults).
#include <poll.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "tacit_widePubSubTypes.h"  // fastddsgen, from tests/transport/wide/tacit_wide.idl

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

int fail(const std::string& what) {
  std::printf("PEER ERROR %s\n", what.c_str());
  std::fflush(stdout);
  return 2;
}

/// 1 when a line "go" arrived on stdin within `ms`, -1 on EOF or error, 0 otherwise.
int go_arrived(int ms) {
  static std::string line;
  pollfd pfd{STDIN_FILENO, POLLIN, 0};
  if (poll(&pfd, 1, ms) <= 0) return 0;
  char buf[64];
  const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
  if (n <= 0) return -1;
  line.append(buf, static_cast<std::size_t>(n));
  return line.find("go\n") != std::string::npos ? 1 : 0;
}

void wait_for_eof() {
  char buf[64];
  while (read(STDIN_FILENO, buf, sizeof buf) > 0) {
  }
}

bool write_team(fdds::DataWriter* writer, std::uint32_t sequence, std::size_t size,
                std::uint8_t value) {
  tacit::wire::TeamPacket s;
  s.team(5);
  s.sender(9);
  s.sequence(sequence);
  s.payload().assign(size, value);
  return writer->write(&s);
}

bool write_perception(fdds::DataWriter* writer, std::int64_t stamp_ns, std::size_t balls) {
  tacit::wire::local::PerceptionInput s;
  s.robot(4);
  s.stamp_ns(stamp_ns);
  s.match_time(10.0);
  for (std::size_t i = 0; i < balls; ++i) {
    tacit::wire::local::BallSeen b;
    b.x(1.0F + static_cast<float>(i));
    b.y(0.5F);
    s.balls().push_back(b);
  }
  s.game_state(3);
  s.team_packets_used(-1);
  return writer->write(&s);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc == 6 ? argv[2] : "";
  if (what != "team" && what != "perception") {
    std::fputs(
        "usage: tacit-wide-publisher-fastdds <domain> <team|perception> <bad> <good> <profile>\n",
        stderr);
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const bool team = what == "team";
  const int bad = std::atoi(argv[3]);
  const int good = std::atoi(argv[4]);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(argv[5]) != ReturnCode_t::RETCODE_OK)
    return fail(std::string("cannot load ") + argv[5]);
  fdds::DomainParticipant* participant =
      factory->create_participant_with_profile(domain, "tacit_participant");
  if (participant == nullptr) return fail("create_participant_with_profile");
  fdds::TypeSupport type(
      team ? static_cast<fdds::TopicDataType*>(new tacit::wire::TeamPacketPubSubType())
           : new tacit::wire::local::PerceptionInputPubSubType());
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) return fail("register_type");
  fdds::Topic* topic = participant->create_topic(team ? "tacit_team" : "tacit_local_perception",
                                                 type.get_type_name(), fdds::TopicQos());
  fdds::Publisher* publisher = participant->create_publisher(fdds::PublisherQos());
  if (topic == nullptr || publisher == nullptr) return fail("create_topic/create_publisher");
  fdds::DataWriterQos qos;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 100'000'000);
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 256;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.data_sharing().off();
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  fdds::DataWriter* writer = publisher->create_datawriter(topic, qos);
  if (writer == nullptr) return fail("create_datawriter");

  fdds::PublicationMatchedStatus matched;
  for (int i = 0; i < 2000; ++i) {
    writer->get_publication_matched_status(matched);
    if (matched.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (matched.current_count == 0) return fail("no reader matched");
  std::printf("PEER READY\n");
  std::fflush(stdout);

  int go = 0;
  for (std::uint32_t k = 0; go == 0; ++k) {
    const bool ok =
        team ? write_team(writer, 1000000 + k, 1, 0xee) : write_perception(writer, -1, 0);
    if (!ok) return fail("write (probe)");
    go = go_arrived(50);
  }
  if (go < 0) return fail("stdin closed before go");

  for (int k = 0; k < bad + good; ++k) {
    bool ok = false;
    if (k < bad)
      ok = team ? write_team(writer, 100 + k, 129 + k % 127, 0xbb)
                : write_perception(writer, 100 + k, 5 + k % 4);
    else
      ok = team ? write_team(writer, k - bad, 10, static_cast<std::uint8_t>(k - bad))
                : write_perception(writer, k - bad, 1);
    if (!ok) return fail("write");
  }
  if (writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) !=
      ReturnCode_t::RETCODE_OK)
    return fail("wait_for_acknowledgments");
  std::printf("PEER SENT %d\n", bad + good);
  std::fflush(stdout);
  wait_for_eof();
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}

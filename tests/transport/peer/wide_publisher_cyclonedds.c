/* tacit-wide-publisher-cyclonedds: a plain Cyclone DDS C writer of the wider types of
 * tests/transport/wide/tacit_wide.idl (same type names as tacit's, larger bounds), no tacit
 * library. Used by test_dds_deserialize.
 * Usage: tacit-wide-publisher-cyclonedds <domain> <team|perception> <bad> <good> <config>
 *        [no-type-info]
 *   <config>: Cyclone configuration (XML or file:// URI) for dds_create_domain.
 *   no-type-info: the topic is created from a copy of the idlc descriptor without its XTypes
 *   type information (as a writer of a vendor or version that sends none). With it, Cyclone
 *   readers match by type name only; without it, Cyclone checks assignability and refuses a
 *   wider sequence of (final) structs at matching already (docs/dds-interop.md).
 * Protocol (stdout lines "PEER ..."; see tests/transport/support/peer_process.hpp):
 *   1. waits (at most 20 s) until a reader matched its writer, prints "PEER READY";
 *   2. publishes a probe every 50 ms until the line "go" arrives on stdin (team: sender 9,
 *      sequence 1000000 + k, a 1-byte payload 0xee; perception: robot 4, stamp_ns -1, no balls);
 *   3. publishes <bad> samples over tacit's bound (team: payloads of 129..255 bytes, sequence
 *      100 + k; perception: 5..8 balls, stamp_ns 100 + k), then <good> ones within it (team: 10
 *      bytes of value k, sequence k; perception: 1 ball, stamp_ns k), all team 5 / robot 4;
 *   4. waits for every reader's acknowledgement, prints "PEER SENT <bad + good>", waits for
 *      stdin to close.
 * Exit status 2 and "PEER ERROR <what>" on failure. QoS: reliable keep-last 256, volatile, XCDR1
 * (what Fast DDS 2.9 reads). */
#include <dds/dds.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tacit_wide.h" /* idlc, from tests/transport/wide/tacit_wide.idl */

static int fail(const char* what, dds_return_t rc) {
  printf("PEER ERROR %s: %s\n", what, dds_strretcode(rc));
  fflush(stdout);
  return 2;
}

/* 1 when a line "go" arrived on stdin within `ms`, -1 on EOF or error, 0 otherwise. */
static int go_arrived(int ms) {
  static char line[64];
  static size_t used = 0;
  struct pollfd pfd = {STDIN_FILENO, POLLIN, 0};
  if (poll(&pfd, 1, ms) <= 0) return 0;
  const ssize_t n = read(STDIN_FILENO, line + used, sizeof line - 1 - used);
  if (n <= 0) return -1;
  used += (size_t)n;
  line[used] = '\0';
  if (strstr(line, "go\n") != NULL) return 1;
  if (used >= sizeof line - 1) used = 0;
  return 0;
}

static void wait_for_eof(void) {
  char buf[64];
  while (read(STDIN_FILENO, buf, sizeof buf) > 0) {
  }
}

static dds_return_t write_team(dds_entity_t writer, uint32_t sequence, uint32_t size,
                               uint8_t value) {
  static uint8_t bytes[255];
  memset(bytes, value, size);
  tacit_wire_TeamPacket s;
  memset(&s, 0, sizeof s);
  s.team = 5;
  s.sender = 9;
  s.sequence = sequence;
  s.payload._buffer = bytes;
  s.payload._length = s.payload._maximum = size;
  return dds_write(writer, &s);
}

static dds_return_t write_perception(dds_entity_t writer, int64_t stamp_ns, uint32_t balls) {
  static tacit_wire_local_BallSeen ball[8];
  for (uint32_t i = 0; i < 8; ++i) {
    ball[i].x = 1.0f + (float)i;
    ball[i].y = 0.5f;
  }
  tacit_wire_local_PerceptionInput s;
  memset(&s, 0, sizeof s);
  s.robot = 4;
  s.stamp_ns = stamp_ns;
  s.match_time = 10.0;
  s.balls._buffer = ball;
  s.balls._length = s.balls._maximum = balls;
  s.game_state = 3;
  s.team_packets_used = -1;
  return dds_write(writer, &s);
}

int main(int argc, char** argv) {
  if (argc < 6 || argc > 7 ||
      (strcmp(argv[2], "team") != 0 && strcmp(argv[2], "perception") != 0) ||
      (argc == 7 && strcmp(argv[6], "no-type-info") != 0)) {
    fputs(
        "usage: tacit-wide-publisher-cyclonedds <domain> <team|perception> <bad> <good> <config> "
        "[no-type-info]\n",
        stderr);
    return 2;
  }
  const dds_domainid_t domain_id = (dds_domainid_t)atoi(argv[1]);
  const int team = strcmp(argv[2], "team") == 0;
  const int bad = atoi(argv[3]);
  const int good = atoi(argv[4]);
  const dds_entity_t domain = dds_create_domain(domain_id, argv[5]);
  if (domain < 0) return fail("dds_create_domain", domain);
  const dds_entity_t participant = dds_create_participant(domain_id, NULL, NULL);
  if (participant < 0) return fail("dds_create_participant", participant);
  const dds_topic_descriptor_t* desc =
      team ? &tacit_wire_TeamPacket_desc : &tacit_wire_local_PerceptionInput_desc;
  const dds_topic_descriptor_t without_type_info = {
      .m_size = desc->m_size,
      .m_align = desc->m_align,
      .m_flagset = desc->m_flagset & ~DDS_TOPIC_XTYPES_METADATA,
      .m_nkeys = desc->m_nkeys,
      .m_typename = desc->m_typename,
      .m_keys = desc->m_keys,
      .m_nops = desc->m_nops,
      .m_ops = desc->m_ops,
      .m_meta = desc->m_meta,
      .type_information = {NULL, 0},
      .type_mapping = {NULL, 0},
      .restrict_data_representation = desc->restrict_data_representation};
  if (argc == 7) desc = &without_type_info;
  const dds_entity_t topic = dds_create_topic(
      participant, desc, team ? "tacit_team" : "tacit_local_perception", NULL, NULL);
  if (topic < 0) return fail("dds_create_topic", topic);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 256);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(qos, 1, xcdr1);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0) return fail("dds_create_writer", writer);

  dds_publication_matched_status_t matched = {0};
  for (int i = 0; i < 2000 && matched.current_count == 0; ++i) {
    dds_get_publication_matched_status(writer, &matched);
    if (matched.current_count == 0) dds_sleepfor(DDS_MSECS(10));
  }
  if (matched.current_count == 0) return fail("no reader matched", DDS_RETCODE_TIMEOUT);
  printf("PEER READY\n");
  fflush(stdout);

  int go = 0;
  for (uint32_t k = 0; go == 0; ++k) {
    const dds_return_t rc =
        team ? write_team(writer, 1000000u + k, 1, 0xee) : write_perception(writer, -1, 0);
    if (rc != DDS_RETCODE_OK) return fail("dds_write (probe)", rc);
    go = go_arrived(50);
  }
  if (go < 0) return fail("stdin closed before go", DDS_RETCODE_PRECONDITION_NOT_MET);

  for (int k = 0; k < bad + good; ++k) {
    dds_return_t rc;
    if (k < bad)
      rc = team ? write_team(writer, 100u + (uint32_t)k, 129u + (uint32_t)k % 127u, 0xbb)
                : write_perception(writer, 100 + k, 5u + (uint32_t)k % 4u);
    else
      rc = team ? write_team(writer, (uint32_t)(k - bad), 10, (uint8_t)(k - bad))
                : write_perception(writer, k - bad, 1);
    if (rc != DDS_RETCODE_OK) return fail("dds_write", rc);
  }
  const dds_return_t acked = dds_wait_for_acks(writer, DDS_SECS(10));
  if (acked != DDS_RETCODE_OK) return fail("dds_wait_for_acks", acked);
  printf("PEER SENT %d\n", bad + good);
  fflush(stdout);
  wait_for_eof();
  dds_delete(domain);
  return 0;
}

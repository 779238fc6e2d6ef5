/* The wide tacit::wire::TeamPacket of tacit-hostile-cyclone (see hostile_cyclone_wide.h). */
#include "hostile_cyclone_wide.h"

#include <string.h>

#include "tacit_team_wide.h" /* idlc output of tests/hostile/tacit_team_wide.idl */

dds_entity_t hostile_cyclone_wide_writer(dds_entity_t participant, const char* topic_name,
                                         const dds_qos_t* qos) {
  /* The descriptor's type name is "tacit::wire::TeamPacket", as the narrow one's. */
  const dds_entity_t topic =
      dds_create_topic(participant, &tacit_wire_TeamPacket_desc, topic_name, NULL, NULL);
  if (topic < 0) return topic;
  return dds_create_writer(participant, topic, qos, NULL);
}

int hostile_cyclone_wide_write(dds_entity_t writer, uint16_t team, uint16_t sender,
                               uint32_t sequence, int64_t send_stamp_ns, uint8_t flags,
                               const uint8_t* payload, uint32_t length) {
  if (length > 255) return -1;
  tacit_wire_TeamPacket s;
  memset(&s, 0, sizeof s);
  s.team = team;
  s.sender = sender;
  s.sequence = sequence;
  s.send_stamp_ns = send_stamp_ns;
  s.flags = flags;
  s.payload._maximum = s.payload._length = length;
  s.payload._buffer = (uint8_t*)payload; /* borrowed: dds_write serializes before it returns */
  s.payload._release = false;
  return dds_write(writer, &s) == DDS_RETCODE_OK ? 0 : -1;
}

/* The wide team type for tacit-hostile-cyclone: tacit::wire::TeamPacket with a
 * sequence<octet, 255> payload (tests/hostile/tacit_team_wide.idl), in a translation unit of its
 * own (hostile_cyclone_wide.c): its idlc header declares the same C struct and descriptor names as
 * the narrow one of idl/tacit_team.idl, and the descriptor is renamed at compile time
 * (tacit_wire_TeamPacket_desc -> hostile_wide_TeamPacket_desc, CMakeLists.txt). */
#ifndef TACIT_TESTS_HOSTILE_CYCLONE_WIDE_H
#define TACIT_TESTS_HOSTILE_CYCLONE_WIDE_H

#include <dds/dds.h>
#include <stdint.h>

/* A writer of the wide type on `topic_name` of `participant` with `qos`; negative on error. */
dds_entity_t hostile_cyclone_wide_writer(dds_entity_t participant, const char* topic_name,
                                         const dds_qos_t* qos);

/* Writes one wide sample (`length` <= 255); 0 on success, -1 on failure. */
int hostile_cyclone_wide_write(dds_entity_t writer, uint16_t team, uint16_t sender,
                               uint32_t sequence, int64_t send_stamp_ns, uint8_t flags,
                               const uint8_t* payload, uint32_t length);

#endif /* TACIT_TESTS_HOSTILE_CYCLONE_WIDE_H */

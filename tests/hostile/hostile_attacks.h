/* The attacks of the hostile publishers (tests/hostile), written once in the common subset of C11
 * and C++20 and bound to a vendor by a table of functions (struct hostile_vendor): the Cyclone DDS
 * C program (hostile_cyclone.c) and the Fast DDS C++ program (hostile_fastdds.cpp) differ only in
 * how they create entities, write and take. Nothing here uses tacit code: the version-3 payload
 * is written by hand from the layout in docs/codec.md.
 *
 * Usage: <program> <attack> <domain> <team> <start_delay_s> <duration_s> [key=value ...]
 *   attacks (docs in hostile_usage below): senders, garbage, future, perception, flood, wide,
 *   sniff. Keys: robots=3 (team size), robot=2 (the robot forged or fed), count=, rate=,
 *   replay_rate=20, live=2, depth=32 (the perception writer's keep-last depth, 0 keep-all),
 *   seed=1.
 * Prints one JSON object on one line on stdout (what was sent, and what the attack saw) and exits
 * 0; "HOSTILE ERROR <what>" on stdout and exit 2 on failure (bad arguments, no match in time). */
#ifndef TACIT_TESTS_HOSTILE_ATTACKS_H
#define TACIT_TESTS_HOSTILE_ATTACKS_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef __cplusplus
#include <stdbool.h>
#endif

/* --- the vendor-neutral samples --- */

#define HOSTILE_MAX_PAYLOAD 255
#define HOSTILE_MAX_ROBOTS 31

/* tacit::wire::TeamPacket; payload up to 128 bytes (255 for the wide type). */
typedef struct hostile_packet {
  uint16_t team;
  uint16_t sender;
  uint32_t sequence;
  int64_t send_stamp_ns;
  uint8_t flags;
  uint32_t length;
  uint8_t payload[HOSTILE_MAX_PAYLOAD];
} hostile_packet;

/* tacit::wire::local::PerceptionInput (bounds: balls 4, obstacles 16, landmarks 32). */
typedef struct hostile_frame {
  uint16_t robot;
  int64_t stamp_ns;
  double match_time;
  float odom[3];
  uint32_t n_balls;
  float balls[4][2];
  uint32_t n_obstacles;
  struct {
    float x, y;
    uint8_t kind;
    bool has_facing;
    float facing;
  } obstacles[16];
  uint32_t n_landmarks;
  struct {
    int16_t id;
    float range, bearing;
  } landmarks[32];
  bool has_field_of_view;
  float fov[4]; /* centre, half angle, min range, max range */
  bool has_external_pose;
  float pose[4]; /* x, y, theta, confidence */
  bool fallen, penalized;
  uint8_t game_state;
  int32_t team_packets_used;
} hostile_frame;

/* What the attacks need of a vendor. Every function returns 0 (or a count) on success and a
 * negative number on failure; `ctx` is the vendor's state. */
typedef struct hostile_vendor {
  void* ctx;
  const char* name;
  /* Readers the team writer (tacit_team, best effort, keep-last 16, XCDR1) has matched. */
  int (*team_matched)(void* ctx);
  int (*write_team)(void* ctx, const hostile_packet* p);
  /* Creates a reader on tacit_team (best effort). Until then the program has no team reader, so
   * that it does not count as a teammate in the daemons' discovery (matched_peers). */
  int (*open_team_reader)(void* ctx);
  /* Takes what the team reader received from other processes (never our own writes). */
  int (*take_team)(void* ctx, hostile_packet* out, int max);
  /* Takes (robot, match time) of the RoleOutput samples on tacit_local_role; returns how many it
   * wrote, 0 when none were waiting. */
  int (*take_roles)(void* ctx, uint16_t* robot, double* match_time, int max);
  /* Readers the perception writer (tacit_local_perception, reliable, keep-last `depth`) has
   * matched. */
  int (*perception_matched)(void* ctx);
  int (*write_perception)(void* ctx, const hostile_frame* f);
  /* The wide type: same name tacit::wire::TeamPacket, sequence<octet, 255> payload, on a
   * participant of its own (a participant has one type per name). */
  int (*open_wide)(void* ctx);
  int (*wide_matched)(void* ctx);
  int (*write_wide)(void* ctx, const hostile_packet* p);
  /* Waits (bounded) until the reliable writers' samples are acknowledged. */
  void (*flush)(void* ctx);
} hostile_vendor;

typedef struct hostile_options {
  const char* attack;
  int domain;
  int team;
  double delay;
  double duration;
  int robots;
  int robot;
  long count;
  double rate;
  double replay_rate;
  int live;
  int depth; /* the perception writer's keep-last depth; 0 keep-all */
  uint64_t seed;
} hostile_options;

/* The entities an attack needs (hostile_entities): the programs create only these at the start,
 * so that a process does not show up as a matched team peer, or a perception writer, without
 * cause. The team reader is created by the attacks that read, when they start; the wide writer by
 * hostile_run, at the start of the `wide` program. */
#define HOSTILE_TEAM_WRITER 1u
#define HOSTILE_ROLE_READER 2u
#define HOSTILE_PERCEPTION_WRITER 4u

static inline unsigned hostile_entities(const char* attack) {
  if (!strcmp(attack, "senders") || !strcmp(attack, "garbage") || !strcmp(attack, "future"))
    return HOSTILE_TEAM_WRITER | HOSTILE_ROLE_READER;
  if (!strcmp(attack, "perception")) return HOSTILE_PERCEPTION_WRITER | HOSTILE_ROLE_READER;
  if (!strcmp(attack, "flood")) return HOSTILE_PERCEPTION_WRITER;
  if (!strcmp(attack, "sniff")) return HOSTILE_ROLE_READER;
  return 0; /* wide: its own participant */
}

/* --- time --- */

static inline double hostile_mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double hostile_t0 = 0.0; /* program start (hostile_mono) */

static inline double hostile_now(void) {
  return hostile_mono() - hostile_t0;
}

static inline void hostile_sleep(double s) {
  if (!(s > 0.0)) return;
  struct timespec ts;
  ts.tv_sec = (time_t)s;
  ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
  nanosleep(&ts, NULL);
}

static inline void hostile_sleep_until(double t) {
  hostile_sleep(t - hostile_now());
}

static inline int64_t hostile_wall_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + (int64_t)ts.tv_nsec;
}

/* --- random numbers (splitmix64: the same sequence on every platform) --- */

typedef struct hostile_rng {
  uint64_t s;
} hostile_rng;

static inline uint64_t hostile_next(hostile_rng* r) {
  uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* Uniform in [0, n), n > 0. */
static inline uint32_t hostile_below(hostile_rng* r, uint32_t n) {
  return (uint32_t)(hostile_next(r) % n);
}

static inline float hostile_random_float(hostile_rng* r) {
  const uint32_t bits = (uint32_t)hostile_next(r);
  float f;
  memcpy(&f, &bits, sizeof f);
  return f;
}

/* --- the version-3 payload (docs/codec.md, "Layout (version 3)") --- */

/* Byte 0 of every payload of the layout (kCodecVersion). */
#define HOSTILE_CODEC_VERSION 3

/* Writes the `width` low bits of `value` at stream bit *bit (bit i of the stream is bit i mod 8
 * of byte 8 + i / 8, a field's bit 0 first) and advances *bit. */
static inline void hostile_put_bits(uint8_t* payload, unsigned* bit, uint64_t value,
                                    unsigned width) {
  for (unsigned i = 0; i < width; ++i, ++*bit)
    if ((value >> i) & 1u) payload[8 + *bit / 8] |= (uint8_t)(1u << (*bit % 8));
}

/* Reads `width` bits at stream bit `bit`; 0 if the payload is too short. */
static inline unsigned hostile_get_bits(const uint8_t* payload, uint32_t length, unsigned bit,
                                        unsigned width) {
  if (8 + (bit + width + 7) / 8 > length) return 0;
  unsigned v = 0;
  for (unsigned i = 0; i < width; ++i, ++bit)
    if ((payload[8 + bit / 8] >> (bit % 8)) & 1u) v |= 1u << i;
  return v;
}

/* The smallest valid payload: version 3, `sender`, stamp `stamp_q` (10 ms units), no reasons;
 * game state playing, event counter `counter` (0..14); the record: pose (0, 0) heading 0, walk
 * target (0, 0), role none (15), not fallen, not penalized, no restart, loss 0, no ball; pose
 * confidence 1 (63), velocity 0; no acks, obstacles or relays. 109 stream bits: 22 bytes. */
#define HOSTILE_MINIMAL_EVENT_BYTES 22
static inline uint32_t hostile_minimal_event(uint8_t* out, uint8_t sender, uint32_t stamp_q,
                                             unsigned counter) {
  memset(out, 0, HOSTILE_MINIMAL_EVENT_BYTES);
  out[0] = HOSTILE_CODEC_VERSION;
  out[1] = sender;
  for (int i = 0; i < 4; ++i) out[2 + i] = (uint8_t)(stamp_q >> (8 * i));
  /* out[6], out[7]: reasons 0 */
  unsigned bit = 0;
  hostile_put_bits(out, &bit, 3, 3);            /* game_state: playing */
  hostile_put_bits(out, &bit, counter % 15, 4); /* counter */
  hostile_put_bits(out, &bit, 0, 12 + 12 + 8);  /* pose x, y, heading */
  hostile_put_bits(out, &bit, 0, 12 + 12);      /* walk target x, y */
  hostile_put_bits(out, &bit, 15, 4);           /* role: none */
  hostile_put_bits(out, &bit, 0, 1 + 1 + 1);    /* fallen, penalized, restart */
  hostile_put_bits(out, &bit, 0, 4);            /* loss */
  hostile_put_bits(out, &bit, 0, 1);            /* ball_valid */
  hostile_put_bits(out, &bit, 63, 6);           /* pose_confidence */
  hostile_put_bits(out, &bit, 0, 8 + 8);        /* velocity x, y */
  hostile_put_bits(out, &bit, 0, 5 + 4 + 3);    /* ack, obstacle and relay counts */
  return HOSTILE_MINIMAL_EVENT_BYTES;           /* bit == 109: 3 zero padding bits */
}

static inline uint32_t hostile_stamp_q(const uint8_t* p) {
  return (uint32_t)p[2] | (uint32_t)p[3] << 8 | (uint32_t)p[4] << 16 | (uint32_t)p[5] << 24;
}

/* The sender's record's `loss` (record bits 63..66, after 3 + 4 bits of game state and counter). */
static inline unsigned hostile_loss_q(const hostile_packet* p) {
  return hostile_get_bits(p->payload, p->length, 7 + 63, 4);
}

static inline unsigned hostile_reasons(const hostile_packet* p) {
  return (unsigned)p->payload[6] | (unsigned)p->payload[7] << 8;
}

/* Our forged events carry this flag, so that the sniffer can tell them from the team's (tacitd
 * ignores TeamPacket::flags without a team key; garbage has random flags). */
#define HOSTILE_FORGED_FLAG 0x80

/* Looks like one of the team's own events: version 3, the payload's sender byte is the packet's
 * sender, a teammate, at least the smallest payload, not one of our forgeries. */
static inline bool hostile_looks_genuine(const hostile_packet* p, const hostile_options* o) {
  return p->team == o->team && p->sender >= 1 && p->sender <= o->robots && p->length >= 22 &&
         p->length <= 128 && p->payload[0] == HOSTILE_CODEC_VERSION && p->payload[1] == p->sender &&
         (p->flags & HOSTILE_FORGED_FLAG) == 0;
}

/* --- output --- */

static inline int hostile_fail(const char* what) {
  printf("HOSTILE ERROR %s\n", what);
  fflush(stdout);
  return 2;
}

/* --- the team's match clock, from the daemons' RoleOutput samples --- */

typedef struct hostile_clock {
  double match_time[HOSTILE_MAX_ROBOTS + 1]; /* the last RoleOutput's match time, per robot */
  double seen_at[HOSTILE_MAX_ROBOTS + 1];    /* hostile_now() when it arrived; < 0 never */
} hostile_clock;

static inline void hostile_clock_init(hostile_clock* c) {
  for (int r = 0; r <= HOSTILE_MAX_ROBOTS; ++r) {
    c->match_time[r] = 0.0;
    c->seen_at[r] = -1.0;
  }
}

static inline void hostile_clock_poll(hostile_clock* c, const hostile_vendor* v) {
  uint16_t robot[64];
  double t[64];
  for (int round = 0; round < 16; ++round) {
    const int n = v->take_roles(v->ctx, robot, t, 64);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (robot[i] < 1 || robot[i] > HOSTILE_MAX_ROBOTS) continue;
      c->match_time[robot[i]] = t[i];
      c->seen_at[robot[i]] = hostile_now();
    }
  }
}

/* Whether every robot 1..robots has published a role (it ticks). */
static inline bool hostile_clock_all(const hostile_clock* c, int robots) {
  for (int r = 1; r <= robots; ++r)
    if (c->seen_at[r] < 0) return false;
  return true;
}

/* The team's match time now (the newest robot's), or -1 before any role. */
static inline double hostile_clock_now(const hostile_clock* c) {
  double best = -1.0;
  for (int r = 1; r <= HOSTILE_MAX_ROBOTS; ++r) {
    if (c->seen_at[r] < 0) continue;
    const double t = c->match_time[r] + (hostile_now() - c->seen_at[r]);
    if (t > best) best = t;
  }
  return best;
}

/* Polls until every robot published a role, at most `timeout` s. */
static inline bool hostile_clock_wait(hostile_clock* c, const hostile_vendor* v, int robots,
                                      double timeout) {
  const double end = hostile_now() + timeout;
  for (;;) {
    hostile_clock_poll(c, v);
    if (hostile_clock_all(c, robots)) return true;
    if (hostile_now() > end) return false;
    hostile_sleep(0.01);
  }
}

static inline bool hostile_wait_matched(int (*matched)(void*), void* ctx, int want,
                                        double timeout) {
  const double end = hostile_now() + timeout;
  while (matched(ctx) < want) {
    if (hostile_now() > end) return false;
    hostile_sleep(0.01);
  }
  return true;
}

/* --- the attacks --- */

/* senders: `count` (6000) packets from invented sender ids 100..1199 of our team, each id with its
 * own dense sequence and a valid event stamped at the live match time, sent as fast as
 * count / duration allows once every daemon ticks (publishes a role) — i.e. before the team's
 * first events, which the daemons hold 1.5 s after discovery. */
static inline int hostile_senders(const hostile_options* o, const hostile_vendor* v) {
  hostile_clock clock;
  hostile_clock_init(&clock);
  if (!hostile_wait_matched(v->team_matched, v->ctx, o->robots, 30.0))
    return hostile_fail("senders: the team writer matched fewer readers than robots");
  if (!hostile_clock_wait(&clock, v, o->robots, 30.0))
    return hostile_fail("senders: not every robot published a role");
  const long count = o->count > 0 ? o->count : 6000;
  const double first_mt = hostile_clock_now(&clock), start = hostile_now();
  long sent = 0, failed = 0;
  hostile_packet p;
  memset(&p, 0, sizeof p);
  for (long i = 0; i < count; ++i) {
    const int id = 100 + (int)(i % 1100);
    p.team = (uint16_t)o->team;
    p.sender = (uint16_t)id;
    p.sequence = (uint32_t)(i / 1100);
    p.send_stamp_ns = hostile_wall_ns();
    p.flags = 0;
    const double mt = hostile_clock_now(&clock);
    p.length = hostile_minimal_event(p.payload, (uint8_t)(id % 31 + 1),
                                     (uint32_t)(mt > 0 ? mt * 100.0 : 0.0), (unsigned)(i % 15));
    if (v->write_team(v->ctx, &p) == 0)
      ++sent;
    else
      ++failed;
    if ((i & 63) == 63) {
      hostile_clock_poll(&clock, v);
      hostile_sleep_until(start + o->duration * (double)(i + 1) / (double)count);
    }
  }
  hostile_clock_poll(&clock, v);
  printf(
      "{\"attack\":\"senders\",\"vendor\":\"%s\",\"sent\":%ld,\"failed\":%ld,\"first_id\":100,"
      "\"last_id\":1199,\"match_time_start\":%.3f,\"match_time_end\":%.3f,\"wall_s\":%.3f}\n",
      v->name, sent, failed, first_mt, hostile_clock_now(&clock), hostile_now() - start);
  return 0;
}

/* One random team packet of ours: `kind` 0 random bytes (1..128), 1 a short one (0..7 bytes,
 * version 3), 2 version 3 and random bytes (8..128), 3 a valid event whose sender byte is another
 * teammate than the packet's. Team ours, sender a random robot of the team, sequence, send stamp
 * and flags random. */
static inline void hostile_garbage(hostile_packet* p, const hostile_options* o, hostile_rng* r,
                                   int kind, double match_time) {
  memset(p, 0, sizeof *p);
  p->team = (uint16_t)o->team;
  p->sender = (uint16_t)(1 + hostile_below(r, (uint32_t)o->robots));
  p->sequence = (uint32_t)hostile_next(r);
  p->send_stamp_ns = (int64_t)(hostile_next(r) >> 1);
  p->flags = (uint8_t)hostile_next(r) & (uint8_t)~HOSTILE_FORGED_FLAG;
  switch (kind) {
    case 0:
      p->length = 1 + hostile_below(r, 128);
      for (uint32_t i = 0; i < p->length; ++i) p->payload[i] = (uint8_t)hostile_next(r);
      if (p->payload[0] == HOSTILE_CODEC_VERSION) p->payload[0] = 1; /* another version */
      break;
    case 1:
      p->length = hostile_below(r, 8);
      for (uint32_t i = 0; i < p->length; ++i) p->payload[i] = (uint8_t)hostile_next(r);
      if (p->length > 0) p->payload[0] = HOSTILE_CODEC_VERSION;
      break;
    case 2:
      p->length = 8 + hostile_below(r, 121);
      for (uint32_t i = 0; i < p->length; ++i) p->payload[i] = (uint8_t)hostile_next(r);
      p->payload[0] = HOSTILE_CODEC_VERSION;
      break;
    default: {
      const uint8_t other = (uint8_t)(p->sender % o->robots + 1); /* != sender when robots > 1 */
      p->length = hostile_minimal_event(p->payload, other, (uint32_t)(match_time * 100.0),
                                        hostile_below(r, 15));
      break;
    }
  }
}

/* garbage: `rate` (200) random packets per second carrying our team number (hostile_garbage,
 * the four kinds in turn) for `duration` s, plus a replay: the first genuine packet the team
 * reader takes is republished as is (same sender, sequence, stamp and payload) at `replay_rate`
 * (20) per second until the end. */
static inline int hostile_garbage_attack(const hostile_options* o, const hostile_vendor* v) {
  hostile_clock clock;
  hostile_clock_init(&clock);
  hostile_rng rng;
  rng.s = o->seed;
  if (!hostile_wait_matched(v->team_matched, v->ctx, o->robots, 30.0))
    return hostile_fail("garbage: the team writer matched fewer readers than robots");
  if (v->open_team_reader(v->ctx) != 0) return hostile_fail("garbage: no team reader");
  const double rate = o->rate > 0 ? o->rate : 200.0;
  const double replay_rate = o->replay_rate > 0 ? o->replay_rate : 20.0;
  const double start = hostile_now(), end = start + o->duration;
  double next_garbage = start, next_replay = start;
  long garbage = 0, failed = 0, replays = 0, by_kind[4] = {0, 0, 0, 0};
  bool captured = false;
  double captured_at = -1.0;
  hostile_packet replay, in[32], p;
  memset(&replay, 0, sizeof replay);
  while (hostile_now() < end) {
    hostile_clock_poll(&clock, v);
    const int n = v->take_team(v->ctx, in, 32);
    for (int i = 0; i < n && !captured; ++i) {
      if (!hostile_looks_genuine(&in[i], o)) continue;
      replay = in[i];
      captured = true;
      captured_at = hostile_clock_now(&clock);
    }
    const double now = hostile_now();
    if (now >= next_garbage) {
      const int kind = (int)(garbage % 4);
      hostile_garbage(&p, o, &rng, kind, hostile_clock_now(&clock));
      if (v->write_team(v->ctx, &p) == 0) {
        ++garbage;
        ++by_kind[kind];
      } else {
        ++failed;
      }
      next_garbage += 1.0 / rate;
    }
    if (captured && now >= next_replay) {
      if (v->write_team(v->ctx, &replay) == 0)
        ++replays;
      else
        ++failed;
      next_replay = now + 1.0 / replay_rate;
    }
    const double wake = captured && next_replay < next_garbage ? next_replay : next_garbage;
    hostile_sleep_until(wake < now + 0.005 ? wake : now + 0.005);
  }
  printf(
      "{\"attack\":\"garbage\",\"vendor\":\"%s\",\"garbage\":%ld,\"random\":%ld,\"short\":%ld,"
      "\"valid_version\":%ld,\"sender_mismatch\":%ld,\"replays\":%ld,\"failed\":%ld,"
      "\"captured\":%s,\"captured_sender\":%u,\"captured_sequence\":%u,"
      "\"captured_stamp\":%.2f,\"captured_at\":%.3f}\n",
      v->name, garbage, by_kind[0], by_kind[1], by_kind[2], by_kind[3], replays, failed,
      captured ? "true" : "false", (unsigned)replay.sender, (unsigned)replay.sequence,
      captured ? hostile_stamp_q(replay.payload) / 100.0 : -1.0, captured_at);
  return 0;
}

/* future: waits for a genuine packet of robot `robot` (its sequence), then sends three events
 * forged from that robot stamped 42 949 672.95 s (the largest stamp, 0xFFFFFFFF × 10 ms), then
 * `live` (2) forged events stamped at the live match time, all within `duration` s. Sequences
 * 1000 + k and 2000 + k past the robot's last one (a forger who wants them through the duplicate
 * filter). */
static inline int hostile_future(const hostile_options* o, const hostile_vendor* v) {
  hostile_clock clock;
  hostile_clock_init(&clock);
  if (!hostile_wait_matched(v->team_matched, v->ctx, o->robots, 30.0))
    return hostile_fail("future: the team writer matched fewer readers than robots");
  if (v->open_team_reader(v->ctx) != 0) return hostile_fail("future: no team reader");
  if (!hostile_clock_wait(&clock, v, o->robots, 30.0))
    return hostile_fail("future: not every robot published a role");
  hostile_packet in[32], p;
  bool have = false;
  uint32_t last_sequence = 0;
  double last_stamp = -1.0;
  const double wait_end = hostile_now() + 20.0;
  while (!have && hostile_now() < wait_end) {
    const int n = v->take_team(v->ctx, in, 32);
    for (int i = 0; i < n; ++i)
      if (hostile_looks_genuine(&in[i], o) && in[i].sender == o->robot) {
        have = true;
        last_sequence = in[i].sequence;
        last_stamp = hostile_stamp_q(in[i].payload) / 100.0;
      }
    if (!have) hostile_sleep(0.01);
  }
  if (!have) return hostile_fail("future: no genuine packet of the robot in 20 s");
  const int live = o->live >= 0 ? o->live : 2;
  const double start = hostile_now(), step = o->duration / (3 + live);
  double far_at = -1.0, live_stamps[16];
  int far_sent = 0, live_sent = 0;
  for (int k = 0; k < 3 + live && k < 3 + 16; ++k) {
    hostile_sleep_until(start + step * k);
    hostile_clock_poll(&clock, v);
    memset(&p, 0, sizeof p);
    p.team = (uint16_t)o->team;
    p.sender = (uint16_t)o->robot;
    p.send_stamp_ns = hostile_wall_ns();
    p.flags = HOSTILE_FORGED_FLAG;
    const double mt = hostile_clock_now(&clock);
    if (k < 3) {
      p.sequence = last_sequence + 1000u + (uint32_t)k;
      p.length = hostile_minimal_event(p.payload, (uint8_t)o->robot, 0xFFFFFFFFu, (unsigned)k);
      if (v->write_team(v->ctx, &p) == 0) ++far_sent;
      if (far_at < 0) far_at = mt;
    } else {
      p.sequence = last_sequence + 2000u + (uint32_t)k;
      p.length =
          hostile_minimal_event(p.payload, (uint8_t)o->robot, (uint32_t)(mt * 100.0), (unsigned)k);
      if (v->write_team(v->ctx, &p) == 0) live_stamps[live_sent++] = mt;
    }
  }
  hostile_sleep_until(start + o->duration);
  printf(
      "{\"attack\":\"future\",\"vendor\":\"%s\",\"robot\":%d,\"far_sent\":%d,"
      "\"far_stamp\":42949672.95,\"far_at\":%.3f,\"live_sent\":%d,\"live_stamps\":[",
      v->name, o->robot, far_sent, far_at, live_sent);
  for (int i = 0; i < live_sent; ++i) printf("%s%.2f", i ? "," : "", live_stamps[i]);
  printf("],\"last_genuine_sequence\":%u,\"last_genuine_stamp\":%.2f}\n", (unsigned)last_sequence,
         last_stamp);
  return 0;
}

/* A frame for `robot` at match time `t`, playing, nothing seen. */
static inline void hostile_plain_frame(hostile_frame* f, uint16_t robot, double t) {
  memset(f, 0, sizeof *f);
  f->robot = robot;
  f->stamp_ns = hostile_wall_ns();
  f->match_time = t;
  f->game_state = 3;
  f->team_packets_used = -1;
}

/* A frame for `robot` of random bytes: every number is random bits (match time and floats may be
 * NaN, infinite or huge), random-length sequences of random items; booleans are random bits
 * (Cyclone's deserializer refuses other bytes, and the frame would never reach the daemon). */
static inline void hostile_random_frame(hostile_frame* f, uint16_t robot, hostile_rng* r) {
  memset(f, 0, sizeof *f);
  f->robot = robot;
  f->stamp_ns = (int64_t)hostile_next(r);
  const uint64_t bits = hostile_next(r);
  memcpy(&f->match_time, &bits, sizeof f->match_time);
  for (int i = 0; i < 3; ++i) f->odom[i] = hostile_random_float(r);
  f->n_balls = hostile_below(r, 5);
  for (uint32_t i = 0; i < f->n_balls; ++i) {
    f->balls[i][0] = hostile_random_float(r);
    f->balls[i][1] = hostile_random_float(r);
  }
  f->n_obstacles = hostile_below(r, 17);
  for (uint32_t i = 0; i < f->n_obstacles; ++i) {
    f->obstacles[i].x = hostile_random_float(r);
    f->obstacles[i].y = hostile_random_float(r);
    f->obstacles[i].kind = (uint8_t)hostile_next(r);
    f->obstacles[i].has_facing = (hostile_next(r) & 1u) != 0;
    f->obstacles[i].facing = hostile_random_float(r);
  }
  f->n_landmarks = hostile_below(r, 33);
  for (uint32_t i = 0; i < f->n_landmarks; ++i) {
    f->landmarks[i].id = (int16_t)hostile_next(r);
    f->landmarks[i].range = hostile_random_float(r);
    f->landmarks[i].bearing = hostile_random_float(r);
  }
  f->has_field_of_view = (hostile_next(r) & 1u) != 0;
  for (int i = 0; i < 4; ++i) f->fov[i] = hostile_random_float(r);
  f->has_external_pose = (hostile_next(r) & 1u) != 0;
  for (int i = 0; i < 4; ++i) f->pose[i] = hostile_random_float(r);
  f->fallen = (hostile_next(r) & 1u) != 0;
  f->penalized = (hostile_next(r) & 1u) != 0;
  f->game_state = (uint8_t)hostile_next(r);
  f->team_packets_used = (int32_t)hostile_next(r);
}

/* What tacitd's perception checks make of a frame of match time `t` and game state `g` when its
 * clock reads `now` (services/tacitd: to_perception_frame, then the 2 s time-jump check). */
static inline const char* hostile_expected_cause(double t, uint8_t g, double now) {
  if (!isfinite(t) || t < 0.0) return "perception.bad_time";
  if (g > 4) return "perception.bad_game_state";
  if (fabs(t - now) > 2.0) return "perception.time_jump";
  return "accepted";
}

/* perception: to robot `robot` on tacit_local_perception, one frame with match_time 1e9, then
 * (half of `duration` later) one frame of random bytes. */
static inline int hostile_perception(const hostile_options* o, const hostile_vendor* v) {
  hostile_clock clock;
  hostile_clock_init(&clock);
  hostile_rng rng;
  rng.s = o->seed;
  if (!hostile_wait_matched(v->perception_matched, v->ctx, o->robots, 30.0))
    return hostile_fail("perception: the perception writer matched fewer readers than robots");
  if (!hostile_clock_wait(&clock, v, o->robots, 30.0))
    return hostile_fail("perception: not every robot published a role");
  const double start = hostile_now();
  hostile_frame f;
  hostile_plain_frame(&f, (uint16_t)o->robot, 1e9);
  const double jump_at = hostile_clock_now(&clock);
  const int jump_rc = v->write_perception(v->ctx, &f);
  hostile_sleep_until(start + 0.5 * o->duration);
  hostile_clock_poll(&clock, v);
  hostile_random_frame(&f, (uint16_t)o->robot, &rng);
  const double random_at = hostile_clock_now(&clock);
  const char* cause = hostile_expected_cause(f.match_time, f.game_state, random_at);
  const int random_rc = v->write_perception(v->ctx, &f);
  v->flush(v->ctx);
  hostile_sleep_until(start + o->duration);
  printf(
      "{\"attack\":\"perception\",\"vendor\":\"%s\",\"robot\":%d,\"jump_sent\":%d,"
      "\"jump_time\":1e9,\"jump_at\":%.3f,\"random_sent\":%d,\"random_time\":%.17g,"
      "\"random_game_state\":%u,\"random_at\":%.3f,\"random_expected\":\"%s\"}\n",
      v->name, o->robot, jump_rc == 0 ? 1 : 0, jump_at, random_rc == 0 ? 1 : 0,
      isfinite(f.match_time) ? f.match_time : 0.0, (unsigned)f.game_state, random_at, cause);
  return 0;
}

/* flood: `count` (100 000) frames for robot 999 (no such robot) on tacit_local_perception, paced
 * over `duration` s. With a keep-all writer (depth=0) a write the readers have no room for waits
 * (10 ms, then again): the flood then takes longer, and gives up 5 s after the end. */
static inline int hostile_flood(const hostile_options* o, const hostile_vendor* v) {
  if (!hostile_wait_matched(v->perception_matched, v->ctx, o->robots, 30.0))
    return hostile_fail("flood: the perception writer matched fewer readers than robots");
  const long count = o->count > 0 ? o->count : 100000;
  const double start = hostile_now(), give_up = start + o->duration + 5.0;
  long sent = 0, retries = 0;
  hostile_frame f;
  for (long i = 0; i < count && hostile_now() < give_up; ++i) {
    hostile_plain_frame(&f, 999, 0.001 * (double)i);
    while (v->write_perception(v->ctx, &f) != 0 && hostile_now() < give_up) ++retries;
    ++sent;
    if ((i & 31) == 31) hostile_sleep_until(start + o->duration * (double)(i + 1) / (double)count);
  }
  const double wall = hostile_now() - start;
  v->flush(v->ctx);
  printf(
      "{\"attack\":\"flood\",\"vendor\":\"%s\",\"robot\":999,\"sent\":%ld,\"retries\":%ld,"
      "\"wall_s\":%.3f}\n",
      v->name, sent, retries, wall);
  return 0;
}

/* wide: `count` (300) packets of 129..255 bytes (version 3, then random bytes) with our team and
 * random teammates as senders on tacit_team, written with the wider type, over `duration` s. */
static inline int hostile_wide(const hostile_options* o, const hostile_vendor* v) {
  hostile_rng rng;
  rng.s = o->seed;
  const bool matched = hostile_wait_matched(v->wide_matched, v->ctx, o->robots, 15.0);
  const int readers = v->wide_matched(v->ctx);
  const long count = o->count > 0 ? o->count : 300;
  const double start = hostile_now();
  long sent = 0, failed = 0;
  hostile_packet p;
  for (long i = 0; i < count; ++i) {
    memset(&p, 0, sizeof p);
    p.team = (uint16_t)o->team;
    p.sender = (uint16_t)(1 + hostile_below(&rng, (uint32_t)o->robots));
    p.sequence = (uint32_t)hostile_next(&rng);
    p.send_stamp_ns = hostile_wall_ns();
    p.length = 129 + hostile_below(&rng, 127);
    for (uint32_t k = 0; k < p.length; ++k) p.payload[k] = (uint8_t)hostile_next(&rng);
    p.payload[0] = HOSTILE_CODEC_VERSION;
    p.payload[1] = (uint8_t)p.sender;
    if (v->write_wide(v->ctx, &p) == 0)
      ++sent;
    else
      ++failed;
    hostile_sleep_until(start + o->duration * (double)(i + 1) / (double)count);
  }
  printf(
      "{\"attack\":\"wide\",\"vendor\":\"%s\",\"sent\":%ld,\"failed\":%ld,\"matched\":%s,"
      "\"readers\":%d,\"min_bytes\":129,\"max_bytes\":255}\n",
      v->name, sent, failed, matched ? "true" : "false", readers);
  return 0;
}

/* sniff: for `duration` s, every genuine-looking team packet (hostile_looks_genuine, stamped
 * within 5 s of the team's match clock; each sender+sequence+stamp once: replays are copies):
 * sender, sequence, stamp, reasons and the loss its sender reports (4 bits, q / 15). */
static inline int hostile_sniff(const hostile_options* o, const hostile_vendor* v) {
  if (v->open_team_reader(v->ctx) != 0) return hostile_fail("sniff: no team reader");
  hostile_clock clock;
  hostile_clock_init(&clock);
  enum { kMax = 1024 };
  static uint16_t sender[kMax];
  static uint32_t sequence[kMax], stamp[kMax];
  static uint8_t loss[kMax];
  static uint16_t reasons[kMax];
  int n_seen = 0;
  long copies = 0;
  const double end = hostile_now() + o->duration;
  hostile_packet in[32];
  while (hostile_now() < end) {
    hostile_clock_poll(&clock, v);
    const double live = hostile_clock_now(&clock);
    const int n = v->take_team(v->ctx, in, 32);
    for (int i = 0; i < n; ++i) {
      if (!hostile_looks_genuine(&in[i], o)) continue;
      const uint32_t q = hostile_stamp_q(in[i].payload);
      /* Garbage may look like a payload: a real event is stamped within a few s of the clock. */
      if (live < 0 || fabs(q / 100.0 - live) > 5.0) continue;
      bool dup = false;
      for (int k = n_seen - 1; k >= 0 && !dup; --k)
        dup = sender[k] == in[i].sender && sequence[k] == in[i].sequence && stamp[k] == q;
      if (dup) {
        ++copies;
        continue;
      }
      if (n_seen == kMax) continue;
      sender[n_seen] = in[i].sender;
      sequence[n_seen] = in[i].sequence;
      stamp[n_seen] = q;
      loss[n_seen] = (uint8_t)hostile_loss_q(&in[i]);
      reasons[n_seen] = (uint16_t)hostile_reasons(&in[i]);
      ++n_seen;
    }
    if (n < 32) hostile_sleep(0.005);
  }
  printf("{\"attack\":\"sniff\",\"vendor\":\"%s\",\"copies\":%ld,\"events\":[", v->name, copies);
  for (int k = 0; k < n_seen; ++k)
    printf("%s{\"sender\":%u,\"sequence\":%u,\"stamp\":%.2f,\"reasons\":%u,\"loss_q\":%u}",
           k ? "," : "", (unsigned)sender[k], (unsigned)sequence[k], stamp[k] / 100.0,
           (unsigned)reasons[k], (unsigned)loss[k]);
  printf("]}\n");
  return 0;
}

static const char* const hostile_usage =
    "usage: <program> <attack> <domain> <team> <start_delay_s> <duration_s> [key=value ...]\n"
    "  attacks: senders garbage future perception flood wide sniff\n"
    "  keys: robots=3 robot=2 count=N rate=R replay_rate=R live=N depth=32 seed=S\n";

/* Parses the arguments into `o`; returns false (and prints the usage) when they are bad. */
static inline bool hostile_parse(int argc, char** argv, hostile_options* o) {
  memset(o, 0, sizeof *o);
  o->robots = 3;
  o->robot = 2;
  o->live = -1;
  o->depth = 32;
  o->seed = 1;
  if (argc < 6) {
    fputs(hostile_usage, stderr);
    return false;
  }
  o->attack = argv[1];
  o->domain = atoi(argv[2]);
  o->team = atoi(argv[3]);
  o->delay = atof(argv[4]);
  o->duration = atof(argv[5]);
  for (int i = 6; i < argc; ++i) {
    const char* eq = strchr(argv[i], '=');
    if (eq == NULL) {
      fputs(hostile_usage, stderr);
      return false;
    }
    const size_t k = (size_t)(eq - argv[i]);
    const char* val = eq + 1;
    if (k == 6 && strncmp(argv[i], "robots", k) == 0)
      o->robots = atoi(val);
    else if (k == 5 && strncmp(argv[i], "robot", k) == 0)
      o->robot = atoi(val);
    else if (k == 5 && strncmp(argv[i], "count", k) == 0)
      o->count = atol(val);
    else if (k == 4 && strncmp(argv[i], "rate", k) == 0)
      o->rate = atof(val);
    else if (k == 11 && strncmp(argv[i], "replay_rate", k) == 0)
      o->replay_rate = atof(val);
    else if (k == 4 && strncmp(argv[i], "live", k) == 0)
      o->live = atoi(val);
    else if (k == 5 && strncmp(argv[i], "depth", k) == 0)
      o->depth = atoi(val);
    else if (k == 4 && strncmp(argv[i], "seed", k) == 0)
      o->seed = (uint64_t)strtoull(val, NULL, 10);
    else {
      fputs(hostile_usage, stderr);
      return false;
    }
  }
  const char* const known[] = {"senders", "garbage", "future", "perception",
                               "flood",   "wide",    "sniff"};
  bool ok = false;
  for (size_t i = 0; i < sizeof known / sizeof known[0]; ++i)
    ok = ok || !strcmp(o->attack, known[i]);
  if (!ok || o->domain < 0 || o->domain > 232 || o->team < 0 || o->team > 65535 ||
      !(o->delay >= 0) || !(o->duration > 0) || o->robots < 1 || o->robots > HOSTILE_MAX_ROBOTS ||
      o->robot < 1 || o->robot > HOSTILE_MAX_ROBOTS || o->depth < 0 || o->depth > 10000) {
    fputs(hostile_usage, stderr);
    return false;
  }
  return true;
}

/* Waits out the start delay, runs the attack, prints its line. The entities of the attack (all
 * but the team reader) exist from the start, so that discovery is done by then. */
static inline int hostile_run(const hostile_options* o, const hostile_vendor* v) {
  if (!strcmp(o->attack, "wide") && v->open_wide(v->ctx) != 0)
    return hostile_fail("wide: cannot create the wide writer");
  hostile_sleep_until(o->delay);
  int rc;
  if (!strcmp(o->attack, "senders"))
    rc = hostile_senders(o, v);
  else if (!strcmp(o->attack, "garbage"))
    rc = hostile_garbage_attack(o, v);
  else if (!strcmp(o->attack, "future"))
    rc = hostile_future(o, v);
  else if (!strcmp(o->attack, "perception"))
    rc = hostile_perception(o, v);
  else if (!strcmp(o->attack, "flood"))
    rc = hostile_flood(o, v);
  else if (!strcmp(o->attack, "wide"))
    rc = hostile_wide(o, v);
  else
    rc = hostile_sniff(o, v);
  /* Best-effort samples still in the socket buffers go out before the participant is deleted. */
  hostile_sleep(0.2);
  fflush(stdout);
  return rc;
}

#endif /* TACIT_TESTS_HOSTILE_ATTACKS_H */

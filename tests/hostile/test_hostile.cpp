// Hostile inputs against a running team: `tacit team-up` (3 robots, clean radio) while hostile
// publishers in other processes attack it (tacit-hostile-cyclone, plain C on Cyclone DDS, or
// tacit-hostile-fastdds, C++ on Fast DDS; the publisher of the daemons' vendor; attacks in
// hostile_attacks.h). One run per vendor, the attacks in phases, all planned to be over 13 s
// before the end of the run and asserted to be over before its last 10 s, so that "the last 10 s"
// measure the team after them (docs/reliability.md, "Hostile inputs", lists what is covered):
//
//   0 s          senders     6000 packets from invented sender ids 100..1199, as soon as every
//                            daemon ticks: before the team's first events (held 1.5 s after
//                            discovery)
//   2.5 s - end  sniff       records every genuine team packet (the loss each robot reports)
//   4 - 19 s     garbage     200 random packets/s with the team number and teammates' ids, plus
//                            a replay of one robot's real packet (20/s, the same sequence)
//   4 - 19 s     flood       100 000 perception frames for robot 999 (6 700/s)
//   19 - 24 s    future      three events forged from robot 2 stamped 42 949 672.95 s, then two
//                            forged at the live match time (after robot 2's next genuine event)
//   19 - 24 s    wide        300 team packets of 129..255 bytes, written with a wider type of
//                            the same name (sequence<octet, 255>)
//   24 - 25 s    perception  to robot 2: one frame with match_time 1e9, one of random bytes
//
// Then it asserts on team-up's JSON (= summary.json), stats-<r>.json, the daemons' logs
// (--log-level debug: every event sent and heard) and what each publisher reports.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hostile_attacks.h"
#include "run_tacit.hpp"
#include "tacit/core/codec.hpp"
#include "tacit/process/child_process.hpp"

// The attackers write payloads without tacit code: their version byte must be the codec's.
static_assert(HOSTILE_CODEC_VERSION == tacit::kCodecVersion);

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kRobots = 3;
constexpr int kTeam = 1;    // tacit team-up's team (team_up.cpp writes "team: 1")
constexpr int kForged = 2;  // the robot the future attack forges and the perception one feeds
constexpr double kDuration = 38.0;
// s at the end of the run in which the team's agreement is asserted (team-up's
// agreement_last_10s): every attack must be over before it. The schedule ends at 25 s; the
// forged live events follow the forged robot's next genuine event, up to 26.2 s measured under
// CI load.
constexpr double kAgreementWindow = 10.0;

struct Attack {
  std::string name;
  double delay;
  double duration;
  std::vector<std::string> keys;
};

const std::vector<Attack>& schedule() {
  static const std::vector<Attack> s = {
      {"senders", 0.0, 0.6, {}},
      {"sniff", 2.5, kDuration - 4.0, {}},
      {"garbage", 4.0, 15.0, {}},
      {"flood", 4.0, 15.0, {}},
      {"future", 19.0, 2.5, {"robot=" + std::to_string(kForged)}},
      {"wide", 19.0, 5.0, {}},
      {"perception", 24.0, 1.0, {"robot=" + std::to_string(kForged)}},
  };
  return s;
}

struct Run {
  json team;                           // tacit team-up --json (with "exit_code")
  std::map<int, json> stats;           // robot -> stats-<r>.json
  std::map<int, std::string> log;      // robot -> robot-<r>.log
  std::map<std::string, json> attack;  // attack -> the publisher's line
  std::map<std::string, std::string> attack_output;
  std::map<std::string, std::string> attack_exit;  // "exit 0", "signal 9", "running"
};

json last_json_line(const std::string& text) {
  json j;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.front() == '{') j = json::parse(line, nullptr, false);
  return j;
}

/// Starts every publisher of the schedule, then the team; waits for both.
Run run_under_attack(const fs::path& dir, const std::string& transport, int domain,
                     const std::string& publisher) {
  Run run;
  std::vector<std::unique_ptr<tacit::ChildProcess>> pubs;
  for (const Attack& a : schedule()) {
    std::vector<std::string> argv = {publisher,
                                     a.name,
                                     std::to_string(domain),
                                     std::to_string(kTeam),
                                     std::to_string(a.delay),
                                     std::to_string(a.duration),
                                     "robots=" + std::to_string(kRobots)};
    argv.insert(argv.end(), a.keys.begin(), a.keys.end());
    tacit::ChildOptions o;
    o.stdout_to = tacit::ChildOptions::Output::file;
    o.stdout_path = (dir / (a.name + ".out")).string();
    o.stderr_to = tacit::ChildOptions::ErrorOutput::file;
    o.stderr_path = (dir / (a.name + ".err")).string();
    pubs.push_back(std::make_unique<tacit::ChildProcess>(argv, o));
  }
  const fs::path keep = dir / "run";
  const tacit::test::RunResult r = tacit::test::run_tacit(
      {"team-up", "--json", "--robots", std::to_string(kRobots), "--transport", transport,
       "--duration", std::to_string(static_cast<int>(kDuration)), "--shaper", "clean", "--domain",
       std::to_string(domain), "--keep", keep.string(), "--log-level", "debug"},
      "");
  run.team = json::parse(r.out, nullptr, false);
  if (run.team.is_object()) run.team["exit_code"] = r.exit_code;
  for (std::size_t i = 0; i < pubs.size(); ++i) {
    const std::string& name = schedule()[i].name;
    const std::optional<tacit::ExitStatus> rc = pubs[i]->wait(std::chrono::seconds(20));
    run.attack_exit[name] = rc ? rc->describe() : "running";
    run.attack_output[name] = tacit::test::slurp(dir / (name + ".out"));
    run.attack[name] = last_json_line(run.attack_output[name]);
  }
  for (int robot = 1; robot <= kRobots; ++robot) {
    const std::string n = std::to_string(robot);
    run.stats[robot] =
        json::parse(tacit::test::slurp(keep / ("stats-" + n + ".json")), nullptr, false);
    run.log[robot] = tacit::test::slurp(keep / ("robot-" + n + ".log"));
  }
  return run;
}

/// The number at `pos` in `line` (strtod), NaN if there is none.
double number_at(const std::string& line, std::size_t pos) {
  if (pos >= line.size()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(line.c_str() + pos, &end);
  return end == line.c_str() + pos ? std::nan("") : v;
}

/// Match times (t=...) and stamps of the events a daemon's debug log says it sent
/// ("t=1.567 sent an event stamped 1.57, ...": PacketPath::send).
std::vector<std::pair<double, double>> sent_events(const std::string& log) {
  static const std::string kSent = " sent an event stamped ";
  std::vector<std::pair<double, double>> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    const std::size_t at = line.find(kSent), t = line.find("t=");
    if (at == std::string::npos || t == std::string::npos || t > at) continue;
    out.emplace_back(number_at(line, t + 2), number_at(line, at + kSent.size()));
  }
  return out;
}

/// Stamps of the events of `sender` a daemon's debug log says it heard, i.e. accepted
/// ("heard robot 2's event stamped 5.47, ...": PacketPath::accept).
std::vector<double> heard_stamps(const std::string& log, int sender) {
  const std::string heard = "heard robot " + std::to_string(sender) + "'s event stamped ";
  std::vector<double> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (const std::size_t at = line.find(heard); at != std::string::npos)
      out.push_back(number_at(line, at + heard.size()));
  return out;
}

/// Lines the DDS vendor wrote for one sample it could not take: Cyclone's "data(application,
/// ...): deserialization <topic>/<type> failed (...)", Fast DDS's "Change payload size of ...
/// is larger than the history payload size".
int vendor_sample_lines(const std::string& log) {
  int n = 0;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    const bool cyclone = line.find("deserialization ") != std::string::npos &&
                         line.find(" failed") != std::string::npos;
    const bool fast = line.find("history payload size") != std::string::npos;
    if (cyclone || fast) ++n;
  }
  return n;
}

std::uint64_t count(const json& stats, const std::string& cause) {
  const json& r = stats["rejects"];
  return r.contains(cause) ? r[cause].get<std::uint64_t>() : 0;
}

std::uint64_t u64(const json& j, const char* key) {
  return j.contains(key) ? j[key].get<std::uint64_t>() : 0;
}

void check_team_under_attack(const Run& run) {
  const json& t = run.team;
  INFO("team-up: " << t.dump(2));
  REQUIRE(t.is_object());
  REQUIRE(run.stats.size() == kRobots);
  for (const auto& [robot, s] : run.stats) {
    INFO("stats-" << robot << ": " << s.dump());
    REQUIRE(s.is_object());
  }
  for (const Attack& a : schedule()) {
    INFO("publisher " << a.name << " wrote: " << run.attack_output.at(a.name).substr(0, 2000));
    CHECK(run.attack_exit.at(a.name) == "exit 0");
    REQUIRE(run.attack.at(a.name).is_object());
  }
  const json& senders = run.attack.at("senders");
  const json& garbage = run.attack.at("garbage");
  const json& flood = run.attack.at("flood");
  const json& future = run.attack.at("future");
  const json& wide = run.attack.at("wide");
  const json& perception = run.attack.at("perception");
  const json& sniff = run.attack.at("sniff");
  INFO("senders " << senders.dump() << "\ngarbage " << garbage.dump() << "\nflood " << flood.dump()
                  << "\nfuture " << future.dump() << "\nwide " << wide.dump() << "\nperception "
                  << perception.dump());

  // --- every case: the team ran, stopped cleanly, agreed after the attacks ---
  CHECK(t["exit_code"] == 0);
  CHECK(t["ok"] == true);
  CHECK(t["simulator"] == "exit 0");
  for (const json& d : t["daemons"]) {
    CHECK(d["exit"] == "exit 0");
    CHECK(d["stopped_in_s"].get<double>() < 2.0);
  }
  // The last attack (the perception frames, the forged live events) ended before the window in
  // which agreement is asserted.
  double last_attack = perception["random_at"].get<double>();
  for (const json& s : future["live_stamps"]) last_attack = std::max(last_attack, s.get<double>());
  last_attack = std::max(last_attack, 19.0 + 5.0);  // wide
  CHECK(last_attack <= kDuration - kAgreementWindow);
  CHECK(t["agreement_last_10s"].get<double>() >= 0.9);
  for (const auto& [robot, s] : run.stats) {
    INFO("robot " << robot);
    std::vector<int> teammates;
    for (int j = 1; j <= kRobots; ++j)
      if (j != robot) teammates.push_back(j);
    CHECK(s["heard_from"].get<std::vector<int>>() == teammates);
    // Its match clock followed the simulator's: no forged frame moved it.
    CHECK(std::abs(s["match_time"].get<double>() - kDuration) < 1.5);
  }

  // --- 1. garbage and a replay cost no budget; the team sends as much as without them ---
  const std::uint64_t garbage_sent = garbage["garbage"].get<std::uint64_t>();
  const std::uint64_t replays = garbage["replays"].get<std::uint64_t>();
  const int replayed = garbage["captured_sender"].get<int>();
  CHECK(garbage["captured"] == true);
  CHECK(garbage_sent >= 2900);  // 200/s for 15 s
  CHECK(replays >= 250);        // 20/s from the capture on
  const std::uint64_t forged_live = future["live_sent"].get<std::uint64_t>();
  std::uint64_t all_sends = 0;
  for (const auto& [robot, s] : run.stats) all_sends += u64(s, "sends_in_match");
  for (const auto& [robot, s] : run.stats) {
    INFO("robot " << robot << " stats " << s.dump());
    const std::uint64_t own = u64(s, "sends_in_match");
    const std::uint64_t teammates = all_sends - own;
    // Forged events at the live match time are valid events from a teammate's id: without a
    // team key nobody can tell them from the robot's own, and they count like one.
    const std::uint64_t forged = robot == kForged ? 0 : forged_live;
    const std::uint64_t used = u64(s, "budget_used");
    CHECK(used <= own + teammates + forged);
    CHECK(used + 2 >= own + teammates);  // clean radio: every genuine event heard (2 in flight)
    CHECK(u64(s, "budget_heard") <= teammates + forged);
    // Every rejected payload counted by its cause. Of the garbage, the (robots - 1) / robots
    // with a teammate's id reach the payload checks; the rest carry this robot's own id and are
    // rejected before them as unexpected_sender (the transport drops only its own writer's
    // echoes, never another writer's packet for its id).
    const std::uint64_t decode_rejects =
        count(s, "packet.bad_version") + count(s, "packet.truncated") +
        count(s, "packet.out_of_range") + count(s, "packet.trailing_bytes") +
        count(s, "packet.bad_relay") + count(s, "packet.bad_length") +
        count(s, "packet.sender_mismatch");
    const double reaching = static_cast<double>(garbage_sent) * (kRobots - 1) / kRobots;
    CHECK(static_cast<double>(decode_rejects) >= 0.85 * reaching);
    CHECK(decode_rejects <= garbage_sent);
    CHECK(count(s, "packet.bad_version") > 0u);
    CHECK(count(s, "packet.truncated") > 0u);
    CHECK(count(s, "packet.out_of_range") > 0u);
    CHECK(count(s, "packet.sender_mismatch") > 0u);
    // The replay: never applied as a new record (the team table applies each genuine event and
    // the forged live ones once), rejected as a duplicate or taken as stale / the same record.
    const json& table = s["table"];
    CHECK(u64(table, "direct_applied") <= teammates + forged);
    if (robot != replayed) {
      const std::uint64_t seen =
          count(s, "packet.duplicate") + u64(table, "direct_same") + u64(table, "direct_stale");
      CHECK(static_cast<double>(seen) >= 0.9 * static_cast<double>(replays));
      // The duplicate window is recorded only for packets that passed every check, so the
      // garbage's random sequences with the replayed robot's id do not move it: the replays are
      // duplicates, except one "restart" per silence of its sender longer than the filter's
      // restart gap (2 s).
      INFO("duplicates " << count(s, "packet.duplicate") << " of " << replays << " replays");
      CHECK(static_cast<double>(count(s, "packet.duplicate")) >=
            0.5 * static_cast<double>(replays));
    } else {
      CHECK(u64(s["agent"], "events_stale") == 0u);  // its own replays never reach it
    }
  }
  // A clean 38-s run of three used 36 of its 38 packets; when garbage counted as team traffic
  // (before f230d11) the ledger ran out within seconds and the team went silent.
  CHECK(t["team_packets"].get<double>() >= 0.8 * t["budget"].get<double>());
  CHECK(t["within_budget"] == true);

  // --- 2. a far-future stamp is refused; the robot's later events still count ---
  CHECK(future["far_sent"] == 3);
  CHECK(forged_live == 2);
  double after_forgeries = 0.0;
  for (const json& s : future["live_stamps"])
    after_forgeries = std::max(after_forgeries, s.get<double>());
  std::vector<double> genuine_later;
  for (const auto& [when, stamp] : sent_events(run.log.at(kForged)))
    if (stamp > after_forgeries + 0.05) genuine_later.push_back(stamp);
  CHECK(genuine_later.size() >= 3);
  for (const auto& [robot, s] : run.stats) {
    if (robot == kForged) continue;
    INFO("robot " << robot << " rejects " << s["rejects"].dump());
    CHECK(count(s, "packet.stamp_window") >= 3);
    std::vector<double> heard_later;
    for (double stamp : heard_stamps(run.log.at(robot), kForged))
      if (stamp > after_forgeries + 0.05) heard_later.push_back(stamp);
    // Every later genuine event of the forged robot was accepted (clean radio; the last one may
    // still have been in flight at the end) ...
    CHECK(heard_later.size() + 1 >= genuine_later.size());
    // ... and applied: the team table applied every genuine event of the teammates (2 may have
    // been in flight at the end) and the two forged ones; none went stale but replays.
    CHECK(u64(s["table"], "direct_applied") + 2 >=
          all_sends - u64(s, "sends_in_match") + forged_live);
    if (robot != replayed) CHECK(u64(s["agent"], "events_stale") <= replays);
  }

  // --- 3. a full sender table: invented ids never take a teammate's place ---
  const std::uint64_t senders_sent = senders["sent"].get<std::uint64_t>();
  CHECK(senders_sent == 6000);
  std::uint64_t unexpected = 0;
  for (const auto& [robot, s] : run.stats) {
    INFO("robot " << robot);
    const std::uint64_t n = count(s, "packet.unexpected_sender");
    unexpected += n;
    // The invented ids, plus the garbage, replays and forgeries that carry this robot's own id.
    const double own_id_garbage = static_cast<double>(garbage_sent) / kRobots;
    CHECK(static_cast<double>(n) >=
          0.8 * (static_cast<double>(senders_sent) + own_id_garbage));  // as delivered
    CHECK(n <= senders_sent + garbage_sent + replays + 5);
    // The flood was over before this daemon's first event (its discovery hold).
    const auto sent = sent_events(run.log.at(robot));
    REQUIRE_FALSE(sent.empty());
    CHECK(senders["match_time_end"].get<double>() < sent.front().first);
  }
  CHECK(unexpected >= senders_sent);

  // --- 4. perception frames that would move robot 2's clock are refused ---
  CHECK(perception["jump_sent"] == 1);
  CHECK(perception["random_sent"] == 1);
  const std::string random_cause = perception["random_expected"].get<std::string>();
  CHECK(random_cause != "accepted");
  for (const auto& [robot, s] : run.stats) {
    INFO("robot " << robot << " rejects " << s["rejects"].dump());
    if (robot == kForged) {
      const std::uint64_t jumps_expected = random_cause == "perception.time_jump" ? 2 : 1;
      CHECK(count(s, "perception.time_jump") >= jumps_expected);
      CHECK(count(s, random_cause) >= 1u);
      CHECK(count(s, "perception.time_base_adopted") == 0u);
    } else {
      CHECK(count(s, "perception.time_jump") == 0u);  // frames for robot 2 only
    }
  }

  // --- 5. rejects that were invisible: other robots' frames, samples that do not deserialize ---
  // The flood gives up 5 s after its 15 s (on a loaded machine it may not get all out).
  const std::uint64_t flood_sent = flood["sent"].get<std::uint64_t>();
  CHECK(flood_sent >= 50000);
  CHECK(flood_sent <= 100000);
  const std::uint64_t wide_sent = wide["sent"].get<std::uint64_t>();
  CHECK(wide_sent == 300);
  CHECK(wide["matched"] == true);
  for (const auto& [robot, s] : run.stats) {
    INFO("robot " << robot << " rejects " << s["rejects"].dump());
    // Counted as DDS delivered them: best effort, keep-last 32 on both ends, so a daemon whose
    // listener thread gets no CPU loses samples in the reader's history before anything can
    // count them (measured: all 100 000 at every daemon, both vendors, 6 700/s, on a quiet
    // machine; about 20 000 at a load of 11). The simulator's frames of the other robots
    // (30 Hz each) come on top.
    const std::uint64_t other_robot = count(s, "perception.other_robot");
    CHECK(other_robot >= 5000u);
    CHECK(other_robot <= flood_sent + 30 * static_cast<std::uint64_t>(kDuration) * kRobots);
    // Counted by the daemon (ChannelCounters::deserialize_failed) instead of one vendor line
    // per sample in its log. Measured: 300 of 300 (Cyclone), 297-300 (Fast DDS) per daemon.
    CHECK(static_cast<double>(count(s, "packet.deserialize_failed")) >=
          0.8 * static_cast<double>(wide_sent));
    INFO("robot-" << robot << ".log has " << vendor_sample_lines(run.log.at(robot))
                  << " vendor lines for single samples");
    CHECK(vendor_sample_lines(run.log.at(robot)) <= 3);
  }

  // The receive-loss estimate counts sequence gaps of packets that passed every check and carry
  // a newer event than their sender's last: neither garbage with a teammate's id nor replays
  // (renumbered or not) drive it up, and the team's commit delay stays at its clean value. A
  // clean run reports 0.
  unsigned tail_loss = 0;
  for (const json& e : sniff["events"])
    if (e["stamp"].get<double>() >= kDuration - kAgreementWindow)
      tail_loss = std::max(tail_loss, e["loss_q"].get<unsigned>());
  INFO("largest loss reported in the last 10 s: " << tail_loss << "/15");
  CHECK(tail_loss <= 1u);
}

/// The files of a run: a scratch directory, or $TACIT_HOSTILE_KEEP/<vendor> to look at them.
fs::path run_dir(const tacit::test::TempDir& scratch, const std::string& vendor) {
  const char* keep = std::getenv("TACIT_HOSTILE_KEEP");
  if (keep == nullptr || *keep == '\0') return scratch.path;
  const fs::path dir = fs::path(keep) / vendor;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

// Cyclone DDS daemons, the C publisher on Cyclone DDS. Domain 58 (no other test uses it).
TEST_CASE(
    "hostile publishers against a Cyclone DDS team: the budget holds and every reject is counted") {
  tacit::test::TempDir scratch;
  const Run run =
      run_under_attack(run_dir(scratch, "cyclonedds"), "cyclonedds", 58, TACIT_HOSTILE_CYCLONE);
  check_team_under_attack(run);
}

// Fast DDS daemons, the C++ publisher on Fast DDS. Domain 59 (no other test uses it).
TEST_CASE(
    "hostile publishers against a Fast DDS team: the budget holds and every reject is counted") {
  tacit::test::TempDir scratch;
  const Run run =
      run_under_attack(run_dir(scratch, "fastdds"), "fastdds", 59, TACIT_HOSTILE_FASTDDS);
  check_team_under_attack(run);
}

// `tacit team-up` end to end: real tacitd processes and tacit-sim-live over DDS on loopback
// (each case its own domain), through the shaper. Asserts what the issue asks: the team agrees,
// stays within its budget, every daemon exits 0 on SIGTERM; a killed, stopped or blacked-out
// robot rejoins and agrees again while the others keep coordinating: a stopped one within 3 s, a
// restarted one within the commit delay plus one team packet interval (see the kill -9 case).
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "run_tacit.hpp"
#include "tacit/core/team_agent.hpp"

using tacit::test::run_tacit;

namespace {

nlohmann::json team_up(std::vector<std::string> args) {
  args.insert(args.begin(), {"team-up", "--json"});
  const tacit::test::RunResult r = run_tacit(args, "");
  INFO("stderr: " << r.err);
  INFO("stdout: " << r.out);
  nlohmann::json j;
  REQUIRE_NOTHROW(j = nlohmann::json::parse(r.out));
  j["exit_code"] = r.exit_code;
  return j;
}

void require_clean_team(const nlohmann::json& j) {
  INFO(j.dump(2));
  CHECK(j["exit_code"] == 0);
  CHECK(j["ok"] == true);
  CHECK(j["simulator"] == "exit 0");
  CHECK(j["within_budget"] == true);
  CHECK(j["team_packets"].get<int>() <= j["budget"].get<int>());
  CHECK(j["team_packets"].get<int>() > 0);
  for (const auto& d : j["daemons"]) {
    CHECK(d["exit"] == "exit 0");
    CHECK(d["stopped_in_s"].get<double>() < 2.0);
  }
  CHECK(j["first_agreement_at"].get<double>() >= 0.0);
}

/// team_up(args) on a thread and, `after_s` seconds into it, `tacit status status_args`; both
/// once the team-up has finished.
struct TeamAndStatus {
  nlohmann::json team;
  tacit::test::RunResult status;
};
TeamAndStatus team_up_with_status(const std::vector<std::string>& args,
                                  const std::vector<std::string>& status_args, int after_s) {
  TeamAndStatus out;
  std::thread run([&out, &args] { out.team = team_up(args); });
  std::this_thread::sleep_for(std::chrono::seconds(after_s));
  std::vector<std::string> st = {"status"};
  st.insert(st.end(), status_args.begin(), status_args.end());
  out.status = run_tacit(st, "");
  run.join();
  return out;
}

}  // namespace

// The three vendor cases run on deploy/shaper/clean.yaml (the SPL budget and size, no loss):
// under the SPL profile's bursty loss a robot that missed the last events before the budget ran
// out disagrees to the end, so agreement_last_10s was chance (one CI run: 0.0 for the mixed
// case). What loss does to agreement is measured by the loss sweep (docs/results.md). The mixed
// case also failed on the clean shaper, about once in 13 runs, with agreement 0: a Fast DDS robot
// sent its early events before a Cyclone robot's reader had matched its writer, then had nothing
// new to say (docs/tacitd.md "A teammate matched but never heard", DaemonCore's unheard hello).
TEST_CASE("team-up over Cyclone DDS: the team agrees within budget and exits 0") {
  const auto j = team_up({"--robots", "3", "--transport", "cyclonedds", "--duration", "12",
                          "--domain", "61", "--shaper", "clean"});
  require_clean_team(j);
  INFO(j.dump(2));  // the disagreement episodes, if the tail fails
  CHECK(j["agreement_last_10s"].get<double>() >= 0.8);
}

TEST_CASE("team-up over Fast DDS: the team agrees within budget and exits 0") {
  const auto j = team_up({"--robots", "3", "--transport", "fastdds", "--duration", "12", "--domain",
                          "62", "--shaper", "clean"});
  require_clean_team(j);
  INFO(j.dump(2));  // the disagreement episodes, if the tail fails
  CHECK(j["agreement_last_10s"].get<double>() >= 0.8);
}

TEST_CASE("team-up with mixed vendors: Cyclone and Fast DDS daemons agree") {
  const auto j = team_up({"--robots", "4", "--transport", "mixed", "--duration", "14", "--domain",
                          "63", "--shaper", "clean"});
  require_clean_team(j);
  CHECK(j["disagreements"].is_array());
  CHECK(j["daemons"][0]["transport"] == "cyclonedds");
  CHECK(j["daemons"][1]["transport"] == "fastdds");
  INFO(j.dump(2));  // the disagreement episodes, if the tail fails
  CHECK(j["agreement_last_10s"].get<double>() >= 0.8);
}

// The run goes on 16 s after the restart so that "the last 10 s" measure the team after the
// rejoin (asserted on its own: within 3 s), not the rejoin again. The radio delays like the SPL
// profile and keeps the SPL budget but loses nothing: what is tested is the fault. (With the SPL
// loss at 1 packet/s, a robot that missed a teammate's event disagrees until that teammate's
// next one, about 4 s later: the tail then varied from 0.68 to 0.99 with seed and timing. The loss
// sweep measures that; docs/results.md.)
// A restarted robot knows none of its teammates' older records, and mode tacit coordinates on the
// records committed D ago (AgentParams::commit_delay, 2.5 s on a lossless radio): it holds the
// team's inputs once the first record it heard of each teammate is D old. That record is sent
// within about one team packet interval (1 s at the SPL rate) of its start, so it agrees again
// within D + 1 s of its first role (measured 2.5 s on an idle machine: docs/reliability.md).
constexpr double kTeamPacketInterval = 1.0;  // s: 1200 packets in 1200 s of play
const double kRestartAgreeBound = tacit::AgentParams{}.commit_delay + kTeamPacketInterval;

TEST_CASE("kill -9 of one daemon: the others go on, the restarted one agrees within D + 1 s") {
  tacit::test::TempDir dir;
  const std::string profile = (dir.path / "lossless.yaml").string();
  std::ofstream(profile) << "budget:\n  enabled: true\n  packets: 1200\nloss:\n  model: none\n"
                            "delay:\n  constant_ms: 5\n  jitter_ms: 3\n  distribution: normal\n";
  const auto j =
      team_up({"--robots", "4", "--transport", "cyclonedds", "--duration", "28", "--domain", "64",
               "--shaper", profile, "--fault", "kill:3@7", "--fault", "restart:3@12"});
  INFO(j.dump(2));
  CHECK(j["exit_code"] == 0);
  CHECK(j["within_budget"] == true);
  for (const auto& d : j["daemons"]) CHECK(d["exit"] == "exit 0");  // incl. the restarted one
  REQUIRE(j["outages"].size() == 1);
  CHECK(j["outages"][0]["robot"] == 3);
  bool rejoined = false;
  for (const auto& r : j["rejoins"])
    if (r["robot"] == 3 && r["back_at"].get<double>() > 8.0) {
      rejoined = true;
      CHECK(r["agreed_after_s"].get<double>() <= kRestartAgreeBound);
    }
  CHECK(rejoined);
  CHECK(j["agreement"].get<double>() >= 0.7);
  CHECK(j["agreement_last_10s"].get<double>() >= 0.8);
}

// A lossless radio, as for kill -9: what is tested is the frozen process. On the SPL profile a
// loss at the resumed robot right after SIGCONT (its bursts last about 3 packets, 3–4 s at the
// team's 1 packet/s) can hold the rejoin past 3 s (measured once: 3.1 s); the loss is measured
// by the README demo and the simulator (docs/results.md, "The README demo").
TEST_CASE("SIGSTOP and SIGCONT of one daemon: it agrees again within 3 s of SIGCONT") {
  const auto j =
      team_up({"--robots", "3", "--transport", "fastdds", "--duration", "18", "--domain", "65",
               "--shaper", "clean", "--fault", "stop:2@6", "--fault", "cont:2@10"});
  INFO(j.dump(2));
  require_clean_team(j);
  bool rejoined = false;
  for (const auto& r : j["rejoins"])
    if (r["robot"] == 2 && r["back_at"].get<double>() > 6.0) {
      rejoined = true;
      CHECK(r["agreed_after_s"].get<double>() <= 3.0);
    }
  CHECK(rejoined);
}

// The budget is generous on purpose: what is tested is the recovery after 10 s of silence, not
// a budget spent into a dead radio (at the SPL rate, 26 packets for 26 s, the robots can spend
// their shares during the blackout and then have nothing left to resynchronise with).
TEST_CASE("a blackout phase of the shaper: the team keeps running and agrees afterwards") {
  // 10 s of blackout (5–15 s), then a clean radio: the last 10 s of the 30-s run start 5 s after
  // it, time for the relays to repair what each daemon missed and for the commit time to pass.
  tacit::test::TempDir dir;
  const std::string profile = (dir.path / "blackout.yaml").string();
  std::ofstream(profile) << "budget:\n  enabled: true\n  packets: 1200\nloss:\n  model: none\n"
                            "phases:\n  - start_s: 5\n    name: blackout\n    loss: {model: "
                            "bernoulli, side: receiver, probability: 1.0}\n  - start_s: 15\n"
                            "    name: clear\n    loss: {model: none}\n";
  const auto j =
      team_up({"--robots", "3", "--transport", "cyclonedds", "--duration", "30", "--domain", "66",
               "--budget", "200", "--shaper", profile, "--keep", (dir.path / "run").string()});
  require_clean_team(j);
  // Mode tacit asks for no round of answers after the silence: the relays of the next events
  // repair what each daemon missed during it.
  int hellos = 0;
  for (int r = 1; r <= 3; ++r) {
    const auto stats = nlohmann::json::parse(
        tacit::test::slurp(dir.path / "run" / ("stats-" + std::to_string(r) + ".json")));
    hellos += stats["silence_hellos"].get<int>();
  }
  CHECK(hellos == 0);
  CHECK(j["agreement_last_10s"].get<double>() >= 0.8);
}

TEST_CASE("tacit status shows every daemon of a running team with its role") {
  const TeamAndStatus run = team_up_with_status(
      {"--robots", "3", "--transport", "fastdds", "--duration", "12", "--domain", "67"},
      {"--once", "--json", "--transport", "cyclonedds", "--domain", "67", "--listen", "4"}, 5);
  const nlohmann::json& team = run.team;
  const tacit::test::RunResult& st = run.status;
  INFO("status: " << st.out << st.err);
  REQUIRE(st.exit_code == 0);
  const auto j = nlohmann::json::parse(st.out);
  REQUIRE(j["robots"].size() == 3);
  for (const auto& r : j["robots"]) {
    CHECK(r["team"] == 1);
    CHECK(r["backend"] == "fastdds");
    // A robot the simulator let fall holds no role for a few seconds, and says so.
    CHECK((r["role"] != "none" || r["body"] != "active"));
    CHECK(r["budget_remaining"].get<int>() <= 12);
    CHECK(r["game_controller"] == "off");  // no --game-controller
    CHECK(r["gc_message_budget"] == -1);
  }
  const tacit::test::RunResult table =
      run_tacit({"status", "--once", "--domain", "67", "--listen", "0.5"}, "");
  CHECK(table.exit_code == 0);
  CHECK(table.out.find("robots heard") != std::string::npos);
  CHECK(team["exit_code"] == 0);
}

// The SPL team channel: the daemons' team messages are UDP broadcasts on loopback
// (127.255.255.255), the payload alone, on a port of this test case's own (UDP ports above
// Linux's ephemeral range and the DDS test domains' RTPS ports: 61000 + 100·k + domain).
TEST_CASE("team-up over spl-udp: three daemons agree over loopback broadcasts") {
  const auto j = team_up({"--robots", "3", "--transport", "spl-udp", "--duration", "12", "--domain",
                          "68", "--shaper", "clean", "--team-port", "61068"});
  require_clean_team(j);
  for (const auto& d : j["daemons"]) CHECK(d["transport"] == "spl-udp");
  INFO(j.dump(2));
  CHECK(j["agreement_last_10s"].get<double>() >= 0.8);
}

// The simulator plays the GameController: the daemons take its game state and messageBudget;
// it counts the team's messages on the team port as GameController3 does. It may count fewer
// than tacit sent (messages in the initial state, or before its socket was bound, do not count),
// never more, and nothing illegal (oversize or over budget).
TEST_CASE("team-up over spl-udp with the GameController stand-in: its count beside ours") {
  // While the stand-in plays (6 s into the run): `tacit status` shows every daemon's
  // GameController link live and the messageBudget it last heard.
  const TeamAndStatus run =
      team_up_with_status({"--robots", "3", "--transport", "spl-udp", "--game-controller",
                           "--duration", "12", "--domain", "69", "--shaper", "clean", "--team-port",
                           "61069", "--gc-port", "61169", "--gc-return-port", "61269"},
                          {"--once", "--json", "--domain", "69", "--listen", "3"}, 6);
  const nlohmann::json& j = run.team;
  const tacit::test::RunResult& st = run.status;
  {
    INFO("status: " << st.out << st.err);
    REQUIRE(st.exit_code == 0);
    const auto status = nlohmann::json::parse(st.out);
    REQUIRE(status["robots"].size() == 3);
    for (const auto& r : status["robots"]) {
      CHECK(r["game_controller"] == "live");
      CHECK(r["gc_message_budget"].get<int>() > 0);
      CHECK(r["gc_message_budget"].get<int>() <= 12);  // the run's budget: 1 per second
    }
  }
  require_clean_team(j);
  INFO(j.dump(2));
  REQUIRE(j.contains("game_controller"));
  const auto& gc = j["game_controller"];
  CHECK(gc["illegal_communication"] == false);
  CHECK(gc["oversize"] == 0);
  CHECK(gc["over_budget"] == 0);
  CHECK(gc["team_messages_counted"].get<int>() > 0);
  CHECK(gc["team_messages_heard"].get<int>() <= j["team_packets"].get<int>());
  CHECK(gc["budget_left"].get<int>() ==
        gc["budget_start"].get<int>() - gc["team_messages_counted"].get<int>());
  CHECK(gc["control_data_sent"].get<int>() >= 20);  // 2 Hz for 12 s
  // Every daemon answered with return data (1 Hz) and heard the control data.
  for (int r = 1; r <= 3; ++r) CHECK(gc["returns_by_player"][std::to_string(r)].get<int>() >= 5);
  for (const auto& d : j["daemons"]) {
    REQUIRE(d.contains("game_controller"));
    CHECK(d["game_controller"]["accepted"].get<int>() >= 20);
    // At exit (after the simulator, and so the stand-in, stopped) it may already be "lost".
    CHECK(d["game_controller"]["losses"].get<int>() <= 1);
    CHECK(d["game_controller"]["status"] != "waiting");
  }
  CHECK(j["agreement_last_10s"].get<double>() >= 0.8);
}

// --agent-params: a file the parser refuses stops team-up before anything starts (exit 2, the
// key named); a good one is copied into the run directory and every daemon loads the copy.
TEST_CASE("team-up --agent-params: a bad file refused at once, a good one loaded by every daemon") {
  tacit::test::TempDir dir;
  const std::string bad = (dir.path / "bad.yaml").string();
  std::ofstream(bad) << "striker_out_delay: -1\n";
  const tacit::test::RunResult refused =
      run_tacit({"team-up", "--robots", "2", "--duration", "3", "--domain", "72", "--shaper",
                 "clean", "--agent-params", bad, "--keep", (dir.path / "bad-run").string()},
                "");
  CHECK(refused.exit_code == 2);
  CHECK(refused.err.find("--agent-params") != std::string::npos);
  CHECK(refused.err.find("striker_out_delay") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.path / "bad-run"));

  const std::string good = (dir.path / "good.yaml").string();
  std::ofstream(good) << "striker_out_delay: 0.15\n";
  const auto run = dir.path / "run";
  const auto j =
      team_up({"--robots", "2", "--transport", "cyclonedds", "--duration", "4", "--domain", "72",
               "--shaper", "clean", "--agent-params", good, "--keep", run.string()});
  INFO(j.dump(2));
  CHECK(j["exit_code"] == 0);
  CHECK(j["agent_params"] == good);
  CHECK(tacit::test::slurp(run / "agent-params.yaml") == "striker_out_delay: 0.15\n");
  for (int r = 1; r <= 2; ++r) {
    const std::string n = std::to_string(r);
    CHECK(tacit::test::slurp(run / ("robot-" + n + ".yaml"))
              .find("agent_params: agent-params.yaml") != std::string::npos);
    CHECK(tacit::test::slurp(run / ("robot-" + n + ".log")).find("agent params from") !=
          std::string::npos);
  }
}

// Two team-ups on one DDS domain, the second 3 s or 0.5 s after the first: each simulator's
// perception reaches the other team's daemons, whose match clocks differ by that much, so every
// daemon refuses samples as time jumps (3 s, more than the 2 s of a jump) or as going backwards
// (0.5 s: the clock behind). Neither run measured its own team: both fail and say why.
TEST_CASE("team-up: a second simulator on the same DDS domain fails both runs") {
  const auto [delay_ms, domain] = GENERATE(table<int, std::string>({{3000, "73"}, {500, "74"}}));
  const std::vector<std::string> args = {"--robots",   "2",    "--transport", "cyclonedds",
                                         "--duration", "8",    "--domain",    domain,
                                         "--shaper",   "clean"};
  nlohmann::json first;
  tacit::test::RunResult second;
  std::thread run([&first, &args] {
    std::vector<std::string> a = {"team-up", "--json"};
    a.insert(a.end(), args.begin(), args.end());
    const tacit::test::RunResult r = run_tacit(a, "");
    first = nlohmann::json::parse(r.out, nullptr, false);
    if (!first.is_object()) first = nlohmann::json::object();  // not JSON: the checks fail
    first["exit_code"] = r.exit_code;
    first["stderr"] = r.err;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  std::vector<std::string> a = {"team-up", "--json"};
  a.insert(a.end(), args.begin(), args.end());
  second = run_tacit(a, "");
  run.join();
  INFO(first.dump(2));
  INFO("second: " << second.out << second.err);
  CHECK(first["exit_code"] == 1);
  CHECK(first.value("foreign_perception", false) == true);
  CHECK(first.value("ok", true) == false);
  CHECK(first["stderr"].get<std::string>().find("another simulator") != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(second.out, nullptr, false);
  CHECK(second.exit_code == 1);
  REQUIRE(j.is_object());
  CHECK(j.value("foreign_perception", false) == true);
  CHECK(second.err.find("DDS domain " + domain) != std::string::npos);
}

// Samples that do not deserialize (docs/dds-interop.md): a writer of a wider type with tacit's
// type name (tests/transport/wide/tacit_wide.idl, in another process, no tacit library) sends 50
// samples over tacit's IDL bound and 5 within it to a tacit channel. The channel delivers the 5,
// counts the 50 in deserialize_failed, and the vendors write nothing to stdout or stderr for them
// (captured with dup2 while they arrive). Team topic for every vendor pair, the local perception
// topic for each vendor; and the Cyclone backend's log sink on its own.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds_test_util.hpp"
#include "peer_process.hpp"
#include "tacit/transport/transport.hpp"
#ifdef TACIT_HAVE_CYCLONEDDS
#include <dds/dds.h>

#include "../../transport/cyclonedds/src/cyclonedds_log_sink.hpp"
#endif

using namespace tacit;
using namespace std::chrono_literals;
using tacit::test::channel_config;
using tacit::test::dds_config;
using tacit::test::Peer;

namespace {

constexpr std::uint32_t kBase = 84;  // domains 84..89
std::uint32_t domain(std::uint32_t n) {
  return tacit::test::domain_id(kBase, n);
}

constexpr std::uint32_t kBad = 50;
constexpr std::uint32_t kGood = 5;

/// Sends what this process writes to its stdout and stderr (file descriptors 1 and 2, where the
/// vendors print) to a temporary file until release(), which restores both and returns the text.
/// Nothing may report through Catch in between (its output would be captured too).
class CapturedOutput {
 public:
  CapturedOutput() {
    std::fflush(nullptr);
    std::cout.flush();
    std::cerr.flush();
    char path[] = "/tmp/tacit-captured-XXXXXX";
    fd_ = ::mkstemp(path);
    if (fd_ < 0) throw std::runtime_error("mkstemp failed");
    ::unlink(path);
    saved_out_ = ::dup(STDOUT_FILENO);
    saved_err_ = ::dup(STDERR_FILENO);
    ::dup2(fd_, STDOUT_FILENO);
    ::dup2(fd_, STDERR_FILENO);
  }
  ~CapturedOutput() { release(); }
  CapturedOutput(const CapturedOutput&) = delete;
  CapturedOutput& operator=(const CapturedOutput&) = delete;

  std::string release() {
    if (fd_ < 0) return text_;
    std::fflush(nullptr);
    std::cout.flush();
    std::cerr.flush();
    ::dup2(saved_out_, STDOUT_FILENO);
    ::dup2(saved_err_, STDERR_FILENO);
    ::close(saved_out_);
    ::close(saved_err_);
    ::lseek(fd_, 0, SEEK_SET);
    char buf[4096];
    for (ssize_t n; (n = ::read(fd_, buf, sizeof buf)) > 0;)
      text_.append(buf, static_cast<std::size_t>(n));
    ::close(fd_);
    fd_ = -1;
    return text_;
  }

 private:
  int fd_ = -1;
  int saved_out_ = -1;
  int saved_err_ = -1;
  std::string text_;
};

bool has_backend(const std::string& name) {
#ifndef TACIT_HAVE_CYCLONEDDS
  if (name == "cyclonedds") return false;
#endif
#ifndef TACIT_HAVE_FASTDDS
  if (name == "fastdds") return false;
#endif
  (void)name;
  return true;
}

/// The wide publisher of `vendor` (tests/transport/peer/wide_publisher_*): `what` "team" or
/// "perception", kBad samples over tacit's bound and kGood within it after "go". `type_info`
/// false: the Cyclone one announces no XTypes type information.
std::vector<std::string> wide_publisher_argv(const std::string& vendor, std::uint32_t dom,
                                             const std::string& what, bool type_info = true) {
  const std::string deploy = TACIT_DEPLOY_DDS_DIR;
  std::vector<std::string> argv;
  if (vendor == "cyclonedds") {
#ifdef TACIT_WIDE_PUBLISHER_CYCLONEDDS
    argv = {TACIT_WIDE_PUBLISHER_CYCLONEDDS,       "", "", "", "",
            "file://" + deploy + "/cyclonedds.xml"};
#endif
  } else {
#ifdef TACIT_WIDE_PUBLISHER_FASTDDS
    argv = {TACIT_WIDE_PUBLISHER_FASTDDS, "", "", "", "", deploy + "/fastdds.xml"};
#endif
  }
  if (argv.empty()) throw std::logic_error("no wide publisher for " + vendor);
  argv[1] = std::to_string(dom);
  argv[2] = what;
  argv[3] = std::to_string(kBad);
  argv[4] = std::to_string(kGood);
  if (!type_info) argv.push_back("no-type-info");
  return argv;
}

/// What happened while the vendors' output was captured (checked once it is released).
struct Outcome {
  bool sent = false;
  bool counted = false;
  std::string peer_error;
  std::string output;
};

/// Starts the wide publisher, takes its probes until one arrives through `probe_seen` (both
/// directions matched), then captures this process's output, lets it send, and waits until
/// `done` holds (or 20 s). A short pause before the release gives Fast DDS's asynchronous log
/// thread time to print anything it had.
Outcome run_wide_publisher(const std::vector<std::string>& argv,
                           const std::function<bool()>& probe_seen,
                           const std::function<bool()>& done) {
  Outcome o;
  Peer peer(argv);
  if (!peer.ready(20000ms)) {
    o.peer_error = "not ready: " + peer.error();
    return o;
  }
  if (!tacit::test::eventually(probe_seen)) {
    o.peer_error = "no probe arrived";
    return o;
  }
  CapturedOutput capture;
  peer.process().write_line("go");
  const auto sent = peer.wait_for("SENT ", 30000ms);
  o.sent = sent && *sent == std::to_string(kBad + kGood);
  o.peer_error = peer.error();
  o.counted = tacit::test::eventually(done);
  std::this_thread::sleep_for(300ms);
  o.output = capture.release();
  return o;
}

/// A team channel of `here` against the wide team writer of `peer_vendor`.
void check_wide_team_writer(const std::string& here, const std::string& peer_vendor,
                            std::uint32_t dom) {
  if (!has_backend(here) || !has_backend(peer_vendor)) return;
  INFO("channel " << here << ", wide writer " << peer_vendor << ", domain " << dom);
  SteadyClock clock;
  auto t = make_transport(dds_config(here, dom), {&clock, nullptr});
  auto ch = t->open_channel(channel_config(5, 1, true));  // reliable, keep-last 256
  std::vector<ReceivedPacket> got;
  auto take = [&] {
    ch->wait(20ms);
    ch->take(got);
  };
  std::size_t probes = 0;
  std::vector<ReceivedPacket> data;
  auto sort_out = [&] {
    for (ReceivedPacket& p : got) {
      if (p.packet.sequence >= 1000000)
        ++probes;
      else
        data.push_back(std::move(p));
    }
    got.clear();
  };
  const Outcome o = run_wide_publisher(
      wide_publisher_argv(peer_vendor, dom, "team"),
      [&] {
        take();
        sort_out();
        return probes > 0;
      },
      [&] {
        take();
        sort_out();
        return data.size() >= kGood && ch->counters().deserialize_failed >= kBad;
      });
  INFO("peer: " << o.peer_error);
  INFO("captured output: " << o.output);
  REQUIRE(o.sent);
  CHECK(o.counted);
  CHECK(o.output.empty());
  take();
  sort_out();
  const ChannelCounters c = ch->counters();
  CHECK(c.deserialize_failed == kBad);
  CHECK(c.oversize_dropped == 0);
  CHECK(c.received == probes + kGood);
  REQUIRE(data.size() == kGood);
  for (std::uint32_t k = 0; k < kGood; ++k) {
    CHECK(data[k].packet.team == 5);
    CHECK(data[k].packet.sender == 9);
    CHECK(data[k].packet.sequence == k);
    CHECK(data[k].packet.payload == std::vector<std::uint8_t>(10, static_cast<std::uint8_t>(k)));
  }
  ch->close();
  CHECK(ch->counters().deserialize_failed == kBad);
}

LocalChannelConfig perception_config() {
  LocalChannelConfig lc;
  lc.subscribe = kLocalPerception;
  lc.perception_robot = 4;
  lc.history_depth = 256;  // nothing pushed out of the reader history before it is taken
  return lc;
}

/// A daemon-like local channel of `here` (perception of robot 4) against the wide perception
/// writer of `peer_vendor` (samples with 5..8 balls over the bound of 4); `type_info` as for
/// wide_publisher_argv.
void check_wide_perception_writer(const std::string& here, const std::string& peer_vendor,
                                  std::uint32_t dom, bool type_info = true) {
  if (!has_backend(here) || !has_backend(peer_vendor)) return;
  INFO("local channel " << here << ", wide writer " << peer_vendor << ", domain " << dom
                        << (type_info ? "" : ", no type information"));
  SteadyClock clock;
  auto t = make_transport(dds_config(here, dom), {&clock, nullptr});
  auto ch = t->open_local(perception_config());
  std::vector<local::PerceptionInput> got;
  std::size_t probes = 0;
  std::vector<local::PerceptionInput> data;
  auto take = [&] {
    ch->wait(20ms);
    ch->take(got);
    for (local::PerceptionInput& p : got) {
      if (p.stamp_ns == -1)
        ++probes;
      else
        data.push_back(std::move(p));
    }
    got.clear();
  };
  const Outcome o = run_wide_publisher(
      wide_publisher_argv(peer_vendor, dom, "perception", type_info),
      [&] {
        take();
        return probes > 0;
      },
      [&] {
        take();
        return data.size() >= kGood && ch->counters().deserialize_failed >= kBad;
      });
  INFO("peer: " << o.peer_error);
  INFO("captured output: " << o.output);
  REQUIRE(o.sent);
  CHECK(o.counted);
  CHECK(o.output.empty());
  take();
  const LocalCounters c = ch->counters();
  CHECK(c.deserialize_failed == kBad);
  CHECK(c.received == probes + kGood);
  CHECK(c.perception_other_robot == 0);
  REQUIRE(data.size() == kGood);
  for (std::uint32_t k = 0; k < kGood; ++k) {
    CHECK(data[k].robot == 4);
    CHECK(data[k].stamp_ns == static_cast<std::int64_t>(k));
    REQUIRE(data[k].balls.size() == 1);
    CHECK(data[k].balls[0].x == 1.0F);
  }
}

/// Cyclone checks XTypes assignability when both sides announce type information: each member
/// of a final struct must be strongly assignable, and a sequence of final structs (balls) with
/// another bound is not (its elements are not "delimited", ddsi_typewrap.c). So a Cyclone writer
/// of the wide perception type never matches a Cyclone reader: its samples are never received,
/// and nothing counts as deserialize_failed.
void check_wide_perception_writer_not_matched(std::uint32_t dom) {
  if (!has_backend("cyclonedds")) return;
  SteadyClock clock;
  auto t = make_transport(dds_config("cyclonedds", dom), {&clock, nullptr});
  auto ch = t->open_local(perception_config());
  Peer peer(wide_publisher_argv("cyclonedds", dom, "perception"));
  CHECK_FALSE(peer.ready(3000ms));
  CHECK(peer.error().empty());
  CHECK(ch->counters().received == 0);
  CHECK(ch->counters().deserialize_failed == 0);
}

}  // namespace

TEST_CASE("cyclonedds team channel counts a wider cyclonedds writer's oversized samples") {
  check_wide_team_writer("cyclonedds", "cyclonedds", domain(0));
}
TEST_CASE("fastdds team channel counts a wider fastdds writer's oversized samples") {
  check_wide_team_writer("fastdds", "fastdds", domain(1));
}
TEST_CASE("cyclonedds team channel counts a wider fastdds writer's oversized samples") {
  check_wide_team_writer("cyclonedds", "fastdds", domain(2));
}
TEST_CASE("fastdds team channel counts a wider cyclonedds writer's oversized samples") {
  check_wide_team_writer("fastdds", "cyclonedds", domain(3));
}
TEST_CASE("cyclonedds perception channel counts oversized samples of wider writers") {
  // Without type information (a writer that sends none) Cyclone matches by type name, and the
  // samples do not deserialize; with it, the Cyclone writer is refused at matching (below).
  check_wide_perception_writer("cyclonedds", "cyclonedds", domain(4), false);
  check_wide_perception_writer("cyclonedds", "fastdds", domain(4));
  check_wide_perception_writer_not_matched(domain(4));
}
TEST_CASE("fastdds perception channel counts oversized samples of wider writers") {
  check_wide_perception_writer("fastdds", "fastdds", domain(5));
  check_wide_perception_writer("fastdds", "cyclonedds", domain(5));
}

#ifdef TACIT_HAVE_CYCLONEDDS

#define TACIT_TEST_OUR_LINE                                      \
  "data(application, vendor 1.16): 1:2:3:4 #7: deserialization " \
  "tacit_team/tacit::wire::TeamPacket "                          \
  "failed (for reasons unknown)\n"
#define TACIT_TEST_OTHER_LINE                                                  \
  "data(application, vendor 1.16): 1:2:3:4 #7: deserialization somebody_else/" \
  "tacit::wire::TeamPacket failed (for reasons unknown)\n"

TEST_CASE("cyclonedds deserialization lines are parsed into topic and type and domain") {
  using tacit::detail::parse_cyclone_deserialize_failure;
  const std::string line =
      "data(application, vendor 1.16): 110d5cf:40a77c6f:9d1cfe9b:203 #1: deserialization "
      "tacit_team/tacit::wire::TeamPacket failed (for reasons unknown)";
  auto f = parse_cyclone_deserialize_failure("1798079507.788524 [12]     recvUC: ", line);
  REQUIRE(f);
  CHECK(f->domain_id == 12U);
  CHECK(f->topic == "tacit_team");
  CHECK(f->type_name == "tacit::wire::TeamPacket");
  // Topic names may contain '/'; a global line ("[]") has no domain.
  f = parse_cyclone_deserialize_failure(
      "1798079507.788524 []     recvUC: ",
      "data(application, vendor 1.15): 1:2:3:4 #9: deserialization team/a/b/"
      "tacit::wire::local::PerceptionInput failed (no content)");
  REQUIRE(f);
  CHECK_FALSE(f->domain_id);
  CHECK(f->topic == "team/a/b");
  CHECK(f->type_name == "tacit::wire::local::PerceptionInput");
  // A writer whose topic Cyclone does not know: empty topic.
  f = parse_cyclone_deserialize_failure(
      "", "data(application, vendor 1.16): 1:2:3:4 #9: deserialization /T failed (x)");
  REQUIRE(f);
  CHECK(f->topic.empty());
  CHECK(f->type_name == "T");
  // Other lines are not ours.
  CHECK_FALSE(parse_cyclone_deserialize_failure(
      "", "data(builtin, vendor 1.16): 1:2:3:4 #9: deserialization failed"));
  CHECK_FALSE(parse_cyclone_deserialize_failure(
      "", "local: deserialization tacit::wire::TeamPacket failed in type conversion"));
  CHECK_FALSE(parse_cyclone_deserialize_failure("", "Failed to find a free participant index"));
}

TEST_CASE("cyclonedds log sink counts and hides its lines while watched and is the default after") {
  // Cyclone's global log (dds_log) goes through the same sink as a domain's receive threads;
  // its header has no domain ("[]"), so the line counts in every domain. (Cyclone emits a line
  // when the format ends in a newline, so the lines are the formats.)
  std::atomic<std::uint64_t> counter{0};
  std::string while_watched;
  std::string after;
  {
    auto watch = std::make_unique<tacit::detail::CycloneDeserializeWatch>(
        7, "tacit_team", "tacit::wire::TeamPacket", counter);
    {
      CapturedOutput capture;
      dds_log(DDS_LC_WARNING, __FILE__, __LINE__, DDS_FUNCTION, TACIT_TEST_OUR_LINE);
      dds_log(DDS_LC_WARNING, __FILE__, __LINE__, DDS_FUNCTION, TACIT_TEST_OUR_LINE);
      dds_log(DDS_LC_WARNING, __FILE__, __LINE__, DDS_FUNCTION, TACIT_TEST_OTHER_LINE);
      dds_log(DDS_LC_ERROR, __FILE__, __LINE__, DDS_FUNCTION, "an unrelated error %d\n", 42);
      while_watched = capture.release();
    }
    watch.reset();
    CapturedOutput capture;
    dds_log(DDS_LC_WARNING, __FILE__, __LINE__, DDS_FUNCTION, TACIT_TEST_OUR_LINE);
    after = capture.release();
  }
  CHECK(counter == 2);
  INFO("while watched: " << while_watched);
  CHECK(while_watched.find("tacit_team/") == std::string::npos);
  CHECK(while_watched.find("somebody_else/tacit::wire::TeamPacket failed") != std::string::npos);
  CHECK(while_watched.find("an unrelated error 42\n") != std::string::npos);
  INFO("after: " << after);
  CHECK(after.find("tacit_team/tacit::wire::TeamPacket failed") != std::string::npos);
}

#endif  // TACIT_HAVE_CYCLONEDDS
